#!/usr/bin/env bash
# Builds and runs the libFuzzer targets of fuzz/ (docs/security.md, "Fuzzing").
#
#   scripts/fuzz.sh [--time SECONDS | --runs N] [--cpu CPU] [--no-asan] [HARNESS...]
#
# HARNESS: dsl (text -> parse -> check), ppddl (PPDDL text -> lower -> print -> parse, check)
# and/or kb (consult + query in the embedded engine); default: dsl and kb, one after the other. --time bounds each harness's run (default 30 s), --runs its
# number of executions instead. --cpu pins the fuzzers to one CPU (taskset) and runs them niced.
# --no-asan builds <build root>/fuzz-noasan instead: libFuzzer and coverage only, -O2, without
# ASan and UBSan, many times faster (the parser and checker run about 30 times faster), for long
# campaigns; replay what it finds in the sanitizer build.
#
#   1. configures <build root>/fuzz with clang++-14, -DRMDP_BUILD_FUZZERS=ON -DRMDP_SANITIZE=ON
#      (libraries instrumented for coverage + ASan + UBSan; incremental on later runs) and builds
#      rmdp_fuzz_<harness>;
#   2. writes seed inputs into <build root>/fuzz/seeds/<harness> from the repository (domains/,
#      tests/5_applications/cli/data/, the DSL manual's examples, kb/*.pl, raw strings of the kb tests);
#   3. runs each fuzzer on its corpus (RMDP_FUZZ_CORPUS, default <repo>/fuzz/corpus/<harness>,
#      gitignored; it grows from run to run) with the seeds and tests/fuzz-regressions/<harness>;
#   4. copies every crash, timeout, out-of-memory and leak input into
#      tests/fuzz-regressions/<harness>/ (replayed by the CTest test fuzz.replay_<harness> of the
#      normal build) and exits 1 if there was any.
#
# Environment: RMDP_BUILD_ROOT (default <repo>/build), RMDP_FUZZ_CORPUS, CXX_FUZZ (default
# clang++-14), CC_FUZZ (default clang-14).
set -euo pipefail

# shellcheck source=scripts/lib.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
cd "${RMDP_ROOT}"

time_limit=30
runs=""
cpu=""
sanitize=ON
harnesses=()
while (($# > 0)); do
  case "$1" in
    --time) time_limit="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --cpu) cpu="$2"; shift 2 ;;
    --no-asan) sanitize=OFF; shift ;;
    -h | --help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed -e '$d' -e 's/^# \{0,1\}//'; exit 0 ;;
    dsl | kb | ppddl) harnesses+=("$1"); shift ;;
    *) rmdp_die "fuzz.sh: unknown argument '$1' (see --help)" ;;
  esac
done
((${#harnesses[@]} > 0)) || harnesses=(dsl kb)
[[ "${time_limit}" =~ ^[1-9][0-9]*$ ]] || rmdp_die "fuzz.sh: --time: expected a positive number of seconds"
[[ -z "${runs}" || "${runs}" =~ ^[1-9][0-9]*$ ]] || rmdp_die "fuzz.sh: --runs: expected a positive count"

cxx="${CXX_FUZZ:-clang++-14}"
cc="${CC_FUZZ:-clang-14}"
command -v "${cxx}" >/dev/null 2>&1 || rmdp_die "fuzz.sh: ${cxx} not found (Debian: apt-get install clang-14 libclang-rt-14-dev)"

build_root="${RMDP_BUILD_ROOT:-${RMDP_ROOT}/build}"
fuzz_dir="${build_root}/fuzz"
opt="-O1"
if [[ "${sanitize}" == OFF ]]; then fuzz_dir="${build_root}/fuzz-noasan" opt="-O2"; fi
corpus_root="${RMDP_FUZZ_CORPUS:-${RMDP_ROOT}/fuzz/corpus}"
regressions="${RMDP_ROOT}/tests/fuzz-regressions"

# 1. Build. RelWithDebInfo at -O1 -g1 (with the sanitizers): symbolised stack traces.
targets=()
for h in "${harnesses[@]}"; do targets+=(--target "rmdp_fuzz_${h}"); done
CC="${cc}" CXX="${cxx}" cmake -S "${RMDP_ROOT}" -B "${fuzz_dir}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="${opt} -g1 -DNDEBUG" -DRMDP_BUILD_FUZZERS=ON -DRMDP_SANITIZE="${sanitize}" \
  -DRMDP_WARNINGS_AS_ERRORS=OFF -DRMDP_BUILD_TESTS=OFF -DRMDP_BUILD_EXAMPLES=OFF -DRMDP_BUILD_BENCH=OFF >/dev/null
cmake --build "${fuzz_dir}" -j"$(nproc)" "${targets[@]}"

# 2. Seeds. raw_strings FILE: the multi-line C++ raw string literals of FILE, one per output file.
raw_strings() {
  awk -v out="$2" '
    !inside && match($0, /R"[A-Za-z_]*\(/) {
      delim = substr($0, RSTART + 2, RLENGTH - 3); rest = substr($0, RSTART + RLENGTH)
      end = index(rest, ")" delim "\"")
      if (end == 0) { inside = 1; n++; file = out "-" n; printf "%s\n", rest > file; next }
    }
    inside {
      end = index($0, ")" delim "\"")
      if (end > 0) { printf "%s", substr($0, 1, end - 1) > file; close(file); inside = 0 }
      else printf "%s\n", $0 > file
    }' "$1"
}
# fenced LANG FILE OUT: the ```LANG blocks of a Markdown file, one per output file.
fenced() {
  awk -v lang="$1" -v out="$3" '
    $0 == "```" lang { inside = 1; n++; file = out "-" n; next }
    inside && $0 == "```" { inside = 0; close(file); next }
    inside { print > file }' "$2"
}
seed_root="${fuzz_dir}/seeds"
seeds_dsl() {
  cp domains/*.rmdp tests/5_applications/cli/data/*.rmdp "$1/"
  fenced rmdp docs/dsl.md "$1/manual"
  fenced rmdp-fragment docs/dsl.md "$1/fragment"
  local f
  for f in tests/2_front_end/dsl/test_parser.cpp tests/support/domain_text.hpp; do raw_strings "${f}" "$1/$(basename "${f}")"; done
}
seeds_ppddl() {
  cp tests/2_front_end/ppddl/diagnostics/*.input "$1/"
  if compgen -G "domains/ppddl/*.pddl" >/dev/null; then cp domains/ppddl/*.pddl "$1/"; fi
  local f
  for f in tests/2_front_end/ppddl/test_*.cpp; do raw_strings "${f}" "$1/$(basename "${f}")"; done
}
seeds_kb() {
  cp kb/*.pl "$1/"
  fenced prolog docs/dsl.md "$1/manual"
  raw_strings tests/2_front_end/kb/test_engine.cpp "$1/test_engine"
  # Goals of the shipped domains as queries ("\n?- GOAL", see fuzz/fuzz_kb.cpp) after their kb file.
  local d goal i
  for d in blocksworld keys_doors navigation; do
    i=0
    while IFS= read -r goal; do
      i=$((i + 1))
      { cat "kb/${d}.pl"; printf '\n?- %s\n' "${goal}"; } >"$1/${d}-goal-${i}"
    done < <(grep -o '{|[^|]*|}' "domains/${d}.rmdp" | sed -e 's/^{|//' -e 's/|}$//' | head -n 20)
  done
}
for h in "${harnesses[@]}"; do
  rm -rf "${seed_root:?}/${h}"
  mkdir -p "${seed_root}/${h}"
  "seeds_${h}" "${seed_root}/${h}"
done

# 3. Run.
runner=()
if [[ -n "${cpu}" ]]; then runner=(taskset -c "${cpu}" nice -n 10); fi
status=0
for h in "${harnesses[@]}"; do
  corpus="${corpus_root}/${h}"
  artifacts="${fuzz_dir}/artifacts/${h}"
  mkdir -p "${corpus}" "${artifacts}" "${regressions}/${h}"
  budget=(-max_total_time="${time_limit}")
  [[ -z "${runs}" ]] || budget=(-runs="${runs}")
  # RMDP_FUZZ_SEED fixes libFuzzer's random seed (0, the default, draws one): with --runs and a
  # fresh corpus the run is then the same on every machine, which is what a test run needs.
  options=(-seed="${RMDP_FUZZ_SEED:-0}" -dict="${RMDP_ROOT}/fuzz/${h}.dict" -timeout=10 -rss_limit_mb=2560 -malloc_limit_mb=2048
    -print_final_stats=1 -artifact_prefix="${artifacts}/")
  if [[ "${h}" == kb ]]; then
    # The engine keeps caches between inputs (atoms, clause indexes): not leaks of one input.
    # No new-function messages: they need the symbolizer, a program (exec is denied there).
    options+=(-max_len=2048 -detect_leaks=0 -print_funcs=0)
  else
    options+=(-max_len=4096)
  fi
  log="${fuzz_dir}/fuzz-${h}.log"
  rmdp_log "fuzzing ${h}: ${budget[*]}, corpus ${corpus} ($(find "${corpus}" -type f | wc -l) inputs), log ${log}"
  start=${SECONDS}
  rc=0
  # ASan: libswipl is not instrumented; its own C-stack checks and signal handling stay as built.
  # The KB engine keeps its caches until the process exits: no leak check at exit either.
  leaks=""
  [[ "${h}" != kb ]] || leaks=":detect_leaks=0"
  ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_stack_use_after_return=0:handle_abort=1${leaks}" \
    "${runner[@]}" "${fuzz_dir}/fuzz/rmdp_fuzz_${h}" "${options[@]}" "${budget[@]}" \
    "${corpus}" "${seed_root}/${h}" "${regressions}/${h}" >"${log}" 2>&1 || rc=$?
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "${log}" | tail -n1)"
  rmdp_log "${h}: exit ${rc}, ${execs:-?} executions in $((SECONDS - start)) s, corpus $(find "${corpus}" -type f | wc -l) inputs ($(du -sk "${corpus}" | cut -f1) KiB)"
  # 4. Findings become regression inputs (libFuzzer names them by content hash).
  found=0
  for f in "${artifacts}"/crash-* "${artifacts}"/timeout-* "${artifacts}"/oom-* "${artifacts}"/leak-* \
    "${artifacts}"/slow-unit-*; do
    [[ -e "${f}" ]] || continue
    case "${f##*/}" in slow-unit-* | *.recorded) continue ;; esac
    cp -n "${f}" "${regressions}/${h}/" && found=$((found + 1))
    rmdp_log "${h}: finding ${f##*/} -> tests/fuzz-regressions/${h}/${f##*/}"
    mv "${f}" "${f}.recorded"
  done
  if ((rc != 0 || found > 0)); then
    rmdp_log "${h}: FAILED (see ${log}; $(grep -m1 -E '^==[0-9]+==ERROR|^SUMMARY|deadly signal|Timeout|out-of-memory' "${log}" || echo 'no summary'))"
    status=1
  fi
done
exit "${status}"
