#!/usr/bin/env bash
# The full test run (the README's test command, and what CI runs through .ci/run).
#
#   1. installs the Debian packages of scripts/packages.txt that are missing (apt-get, as root or via sudo),
#      and checks that every C++ file is clang-formatted (scripts/check_format.sh);
#   2. build/test: RelWithDebInfo with -DRMDP_WARNINGS_AS_ERRORS=ON (configuring fails on a library
#      that depends on a higher layer or an undeclared peer) and -DRMDP_UNIT_TESTS=UNSANITIZED (of
#      the Catch2 programs only those with checks that cannot run under the sanitizers), then
#      ctest: every script test (the CLI's, the examples', security, SLURM, benchmark smoke
#      runs), the layering checks (layering.includes scans every rmdp include of include/ and src/;
#      layering.scanner.* and layering.configure.* show both checks failing on a violation), the
#      package consumer test (cmake --install + find_package(rmdp) from a separate project) and the
#      subproject test (add_subdirectory(rmdp) from a separate project, installing nothing of rmdp);
#   3. build/asan: RelWithDebInfo with -DRMDP_SANITIZE=ON (AddressSanitizer + UBSan; warnings are
#      errors there too, but for GCC's false -Wmaybe-uninitialized under the sanitizers), every
#      Catch2 program, then ctest with halt_on_error, detect_leaks (when LSan works) and stack
#      traces. Each unit test is compiled once, in the build that checks the most;
#   4. build/fuzz: a short fuzz run, scripts/fuzz.sh --runs RMDP_FUZZ_RUNS_DSL (default 20000) and
#      RMDP_FUZZ_RUNS_KB (default 8000) from seed 1 on a fresh corpus (clang-14, libFuzzer + ASan +
#      UBSan); a crash input is copied into tests/fuzz-regressions/ and fails the run.
#
# Idempotent: existing build folders are reused (incremental builds). Exits non-zero on any failure.
# Environment: RMDP_BUILD_ROOT (default <repo>/build) moves both build folders elsewhere;
# CTEST_PARALLEL (default 2) sets ctest -j; RMDP_FUZZ_SECONDS (default 30) the fuzz time per target.
set -euo pipefail

# shellcheck source=scripts/lib.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
cd "${RMDP_ROOT}"

build_root="${RMDP_BUILD_ROOT:-${RMDP_ROOT}/build}"
test_dir="${build_root}/test"
asan_dir="${build_root}/asan"
ctest_jobs="${CTEST_PARALLEL:-2}"

start_all=${SECONDS}
step="start"
summary=()
on_exit() {
  local rc=$?
  if ((rc == 0)); then
    printf 'test.sh: PASSED in %ss: %s\n' "$((SECONDS - start_all))" "${summary[*]}"
  else
    printf 'test.sh: FAILED (exit %s) during: %s [done before: %s]\n' "${rc}" "${step}" "${summary[*]:-nothing}"
  fi
}
trap on_exit EXIT

# run_ctest <build dir> <label>: runs the folder's tests; records "<label>: N tests passed".
run_ctest() {
  local dir="$1" label="$2" log
  log="${dir}/ctest-output.log"
  (cd "${dir}" && ctest --output-on-failure --no-tests=error -j"${ctest_jobs}") 2>&1 | tee "${log}"
  local count
  count="$(sed -n 's/.*tests passed, 0 tests failed out of \([0-9]*\).*/\1/p' "${log}" | tail -n1)"
  summary+=("${label} ${count:-?} tests passed;")
}

# Does LeakSanitizer work here? It cannot run under ptrace (gdb, strace, some sandboxes): then
# detect_leaks=1 would make every test fail, so it is switched off with a warning.
lsan_works() {
  local dir="$1/lsan-probe"
  mkdir -p "${dir}"
  printf '#include <cstdio>\nint main() { volatile int* p = new int[4]; p[0] = 1; p = nullptr; std::puts("x"); return 0; }\n' \
    >"${dir}/leak.cpp"
  "${CXX:-c++}" -fsanitize=address -g "${dir}/leak.cpp" -o "${dir}/leak" >/dev/null 2>&1 || return 1
  local out
  out="$(ASAN_OPTIONS=detect_leaks=1 "${dir}/leak" 2>&1 || true)"
  [[ "${out}" == *"LeakSanitizer: detected memory leaks"* ]]
}

step="installing missing packages"
rmdp_ensure_packages

step="checking the formatting (clang-format-14)"
"${RMDP_ROOT}/scripts/check_format.sh"
summary+=("formatting checked;")

step="building ${test_dir} (RelWithDebInfo, warnings as errors)"
t0=${SECONDS}
# -g1 (line tables: enough for failure backtraces) instead of -g: the Spirit and nlohmann TUs
# compile markedly faster, which keeps the whole CI within its time budget on 2 cores.
rmdp_configure_build "${test_dir}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DRMDP_WARNINGS_AS_ERRORS=ON -DRMDP_SANITIZE=OFF -DRMDP_BUILD_TESTS=ON -DRMDP_UNIT_TESTS=UNSANITIZED \
  -DRMDP_BUILD_EXAMPLES=ON -DRMDP_BUILD_BENCH=ON -DRMDP_PYTHON=ON -DPython3_EXECUTABLE=/usr/bin/python3
summary+=("${test_dir#"${RMDP_ROOT}/"} built in $((SECONDS - t0))s,")
step="ctest in ${test_dir}"
run_ctest "${test_dir}" "${test_dir#"${RMDP_ROOT}/"}"

step="building ${asan_dir} (RelWithDebInfo, ASan+UBSan)"
t0=${SECONDS}
# -Werror but for -Wmaybe-uninitialized: sanitizer instrumentation makes GCC report false positives
# of it (inside std::regex/std::function); build/test keeps it an error for everything it builds.
# -O1 -g1: sanitizer builds need little optimisation and line tables only; the benchmarks are not
# built here (their smoke tests run in build/test; they time code, they test nothing ASan adds).
# The test programs' own code at -O0 (RMDP_TEST_CXX_FLAGS): under the sanitizers a Catch2 file
# compiles in about half the time, and the libraries they test stay at -O1.
rmdp_configure_build "${asan_dir}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DRMDP_WARNINGS_AS_ERRORS=ON -DRMDP_SANITIZE=ON -DRMDP_BUILD_TESTS=ON -DRMDP_UNIT_TESTS=ALL -DRMDP_TEST_CXX_FLAGS=-O0 \
  -DRMDP_BUILD_EXAMPLES=ON -DRMDP_BUILD_BENCH=OFF -DRMDP_PYTHON=OFF
summary+=("${asan_dir#"${RMDP_ROOT}/"} built in $((SECONDS - t0))s,")

step="ctest in ${asan_dir}"
detect_leaks=0
if lsan_works "${asan_dir}"; then
  detect_leaks=1
else
  rmdp_log "warning: LeakSanitizer does not work here (ptrace?): running with detect_leaks=0"
fi
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=${detect_leaks}:print_stacktrace=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
run_ctest "${asan_dir}" "${asan_dir#"${RMDP_ROOT}/"} (detect_leaks=${detect_leaks})"

step="fuzzing (scripts/fuzz.sh in ${build_root}/fuzz)"
t0=${SECONDS}
# A fixed number of executions from a fixed seed on a fresh corpus (the seeds and every kept
# regression input): the same inputs on every machine and every run, so the test command cannot
# turn red by chance; longer, randomised campaigns are scripts/fuzz.sh's own default.
fuzz_corpus="${build_root}/fuzz/test-corpus"
fuzz_runs_dsl="${RMDP_FUZZ_RUNS_DSL:-20000}"
fuzz_runs_kb="${RMDP_FUZZ_RUNS_KB:-8000}"
rm -rf "${fuzz_corpus}"
# The sanitizer options above are ctest's; the fuzzers bring their own.
for target in dsl:"${fuzz_runs_dsl}" kb:"${fuzz_runs_kb}"; do
  env -u ASAN_OPTIONS -u UBSAN_OPTIONS RMDP_BUILD_ROOT="${build_root}" RMDP_FUZZ_SEED=1 \
    RMDP_FUZZ_CORPUS="${fuzz_corpus}" "${RMDP_ROOT}/scripts/fuzz.sh" --runs "${target#*:}" "${target%%:*}"
done
summary+=("fuzzing ${fuzz_runs_dsl} + ${fuzz_runs_kb} executions without a finding ($((SECONDS - t0))s with the build);")
step="done"
