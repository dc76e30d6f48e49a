#!/usr/bin/env bash
# Mutation check: applies each one-line mutant of scripts/mutants.txt to the source tree, rebuilds
# the test programs it names, runs their tests and records whether the suite kills the mutant.
# Not part of CI: it takes minutes (see docs/architecture.md, "Testing").
#
#   scripts/mutants.sh [-n] [NAME_REGEX]
#
#   -n          only check the list: every `from` must select exactly one line of its file
#   NAME_REGEX  run only the mutants whose name matches this extended regular expression
#
# The mutants are applied in place, one at a time, to the files of this checkout (build folder
# build/mutants, so ccache serves every unchanged object from the other build folders). The
# original bytes of the file are kept and written back after each mutant, on error, and on Ctrl-C
# or kill (trap); uncommitted changes survive. Do not edit or build the listed source files while
# it runs. Before the mutants, the union of their tests must pass on the unchanged tree.
#
# Environment: MUTANTS_LIST (default scripts/mutants.txt), MUTANTS_BUILD_DIR (default
# build/mutants), MUTANTS_TIMEOUT (seconds per test, default 120; a mutant whose tests time out is
# killed), MUTANTS_JOBS (build parallelism, default 2), CCACHE_DIR / CCACHE_BASEDIR as for ccache.
#
# Exit status: 0 when every mutant was killed or its survival is explained by a `note:` in the list;
# 1 when a survivor has no note, a mutant does not build, or an entry of the list is malformed;
# 2 when the tests fail without any mutant.
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
list="${MUTANTS_LIST:-${root}/scripts/mutants.txt}"
build="${MUTANTS_BUILD_DIR:-${root}/build/mutants}"
test_timeout="${MUTANTS_TIMEOUT:-120}"
jobs="${MUTANTS_JOBS:-2}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "${root}")}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"

check_only=0
if [[ "${1:-}" == "-n" ]]; then
  check_only=1
  shift
fi
only="${1:-}"

die() { printf 'mutants.sh: %s\n' "$*" >&2; exit 1; }
[[ -f "${list}" ]] || die "no mutant list at ${list}"

# ---------------------------------------------------------------- the list
# Records of `key: value` lines separated by blank lines; `#` starts a comment line. Keys: name,
# file (relative to the repository), from (a whole line, compared without its indentation, or else
# a substring that occurs in exactly one line), to (what replaces `from`), targets (CMake targets
# to build), tests (ctest -R regular expression), note (optional, repeatable: why a survivor is
# equivalent).
names=() files=() froms=() tos=() targets=() tests=() notes=()
declare -A seen=()
record_line=0
flush() {
  [[ -z "${r_name}${r_file}${r_from}${r_to}${r_targets}${r_tests}" ]] && return 0
  local what
  for what in name file from targets tests; do
    local v="r_${what}"
    [[ -n "${!v}" ]] || die "${list}:${record_line}: the mutant ${r_name:-?} has no ${what}:"
  done
  [[ "${r_has_to}" == 1 ]] || die "${list}:${record_line}: the mutant ${r_name} has no to:"
  [[ -z "${seen[${r_name}]:-}" ]] || die "${list}:${record_line}: a second mutant named ${r_name}"
  seen[${r_name}]=1
  if [[ -z "${only}" || "${r_name}" =~ ${only} ]]; then
    names+=("${r_name}") files+=("${r_file}") froms+=("${r_from}") tos+=("${r_to}")
    targets+=("${r_targets}") tests+=("${r_tests}") notes+=("${r_note}")
  fi
}
reset_record() { r_name="" r_file="" r_from="" r_to="" r_has_to=0 r_targets="" r_tests="" r_note=""; }
reset_record
n=0
while IFS= read -r line || [[ -n "${line}" ]]; do
  n=$((n + 1))
  if [[ "${line}" =~ ^[[:space:]]*$ ]]; then
    flush
    reset_record
    continue
  fi
  [[ "${line}" =~ ^[[:space:]]*# ]] && continue
  [[ "${line}" =~ ^([a-z]+):[[:space:]]?(.*)$ ]] || die "${list}:${n}: expected 'key: value', got: ${line}"
  key="${BASH_REMATCH[1]}" value="${BASH_REMATCH[2]}"
  value="${value#"${value%%[![:space:]]*}"}"  # strip leading blanks
  value="${value%"${value##*[![:space:]]}"}"  # and trailing ones
  [[ -z "${r_name}${r_file}${r_from}${r_to}${r_targets}${r_tests}" ]] && record_line=${n}
  case "${key}" in
    name) r_name="${value}" ;;
    file) r_file="${value}" ;;
    from) r_from="${value}" ;;
    to) r_to="${value}" r_has_to=1 ;;
    targets) r_targets="${value}" ;;
    tests) r_tests="${value}" ;;
    note) r_note="${r_note:+${r_note} }${value}" ;;
    *) die "${list}:${n}: unknown key '${key}'" ;;
  esac
done <"${list}"
flush
((${#names[@]} > 0)) || die "no mutant${only:+ matches '${only}'}"

# mutate <file> <from> <to> <out>: writes the mutated file to <out>, prints the line number.
mutate() {
  MUT_FROM="$2" MUT_TO="$3" perl -e '
    my ($from, $to) = @ENV{qw(MUT_FROM MUT_TO)};
    open(my $in, "<", $ARGV[0]) or die "cannot read $ARGV[0]: $!\n";
    my @lines = <$in>;
    my @exact = grep { (my $t = $lines[$_]) =~ s/^\s+|\s+$//g; $t eq $from } 0 .. $#lines;
    my @hits = @exact == 1 ? @exact : grep { index($lines[$_], $from) >= 0 } 0 .. $#lines;
    die(scalar(@hits) . " lines of $ARGV[0] match `$from`\n") if @hits != 1;
    my $i = $hits[0];
    substr($lines[$i], index($lines[$i], $from), length $from) = $to;
    open(my $out, ">", $ARGV[1]) or die "cannot write $ARGV[1]: $!\n";
    print $out @lines;
    print $i + 1, "\n";' "$1" "$4"
}

mkdir -p "${build}/logs"
scratch="${build}/mutant.tmp"
bad=0
lines=()
for i in "${!names[@]}"; do
  f="${root}/${files[i]}"
  if [[ ! -f "${f}" ]]; then
    printf 'invalid   %s: no file %s\n' "${names[i]}" "${files[i]}"
    bad=1
    lines+=(0)
    continue
  fi
  if ! l="$(mutate "${f}" "${froms[i]}" "${tos[i]}" "${scratch}" 2>&1)"; then
    printf 'invalid   %s: %s' "${names[i]}" "${l}"
    bad=1
    lines+=(0)
    continue
  fi
  if cmp -s "${f}" "${scratch}"; then
    printf 'invalid   %s: from and to are the same text\n' "${names[i]}"
    bad=1
  fi
  lines+=("${l}")
done
rm -f "${scratch}"
((bad == 0)) || die "fix the list first"
if ((check_only)); then
  for i in "${!names[@]}"; do printf '%-34s %s:%s\n' "${names[i]}" "${files[i]}" "${lines[i]}"; done
  printf 'mutants.sh: %d mutants, each selects exactly one line\n' "${#names[@]}"
  exit 0
fi

# ---------------------------------------------------------------- restoring
backup="${build}/original.bak"
current=""  # the file that holds a mutant, if any
restore() {
  [[ -n "${current}" ]] || return 0
  # cat keeps the file's inode and mode; the new mtime makes the next build recompile its
  # dependents (from ccache: the bytes are the original ones).
  cat "${backup}" >"${current}" && cmp -s "${backup}" "${current}" ||
    { printf 'mutants.sh: COULD NOT RESTORE %s: its original is %s\n' "${current}" "${backup}" >&2; exit 3; }
  current=""
}
trap 'restore' EXIT
trap 'restore; printf "\nmutants.sh: interrupted; the source tree is unchanged\n" >&2; exit 130' INT TERM HUP

# ---------------------------------------------------------------- build and baseline
if [[ ! -f "${build}/CMakeCache.txt" ]]; then
  # The flags of the development build, so that ccache serves the unchanged objects.
  cmake -S "${root}" -B "${build}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DRMDP_WARNINGS_AS_ERRORS=ON -DRMDP_SANITIZE=OFF -DRMDP_BUILD_TESTS=ON -DRMDP_BUILD_EXAMPLES=OFF \
    -DRMDP_BUILD_BENCH=OFF -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache \
    >"${build}/logs/configure.log" 2>&1 || die "cmake configure failed: ${build}/logs/configure.log"
fi

all_targets="$(printf '%s\n' "${targets[@]}" | tr ' ' '\n' | sort -u | tr '\n' ' ')"
# Top-level alternation needs no parentheses (CMake's regular expressions allow only a few groups).
all_tests="$(printf '%s\n' "${tests[@]}" | sort -u | paste -sd '|')"
run_tests() {  # run_tests <regex> <log>
  (cd "${build}" && ctest -R "$1" --no-tests=error --timeout "${test_timeout}" -j1 --output-on-failure >"$2" 2>&1)
}
started=${SECONDS}
printf 'mutants.sh: %d mutants; building %s\n' "${#names[@]}" "${all_targets}"
# shellcheck disable=SC2086
cmake --build "${build}" -j"${jobs}" --target ${all_targets} >"${build}/logs/baseline.build.log" 2>&1 ||
  die "the unchanged tree does not build: ${build}/logs/baseline.build.log"
if ! run_tests "${all_tests}" "${build}/logs/baseline.test.log"; then
  printf 'mutants.sh: the tests fail without any mutant: %s\n' "${build}/logs/baseline.test.log" >&2
  exit 2
fi
printf 'mutants.sh: baseline passes (%s tests, %ss)\n' \
  "$(grep -c 'Test *#' "${build}/logs/baseline.test.log")" "$((SECONDS - started))"

# ---------------------------------------------------------------- the mutants
killed=0 survived=0 stillborn=0 unexplained=0
survivors=()
results="${build}/results.txt"
: >"${results}"
for i in "${!names[@]}"; do
  name="${names[i]}" f="${root}/${files[i]}"
  t0=${SECONDS}
  cp -p "${f}" "${backup}"
  current="${f}"
  mutate "${backup}" "${froms[i]}" "${tos[i]}" "${build}/mutant.tmp" >/dev/null || die "cannot apply ${name}"
  cat "${build}/mutant.tmp" >"${f}"
  # shellcheck disable=SC2086
  if ! cmake --build "${build}" -j"${jobs}" --target ${targets[i]} >"${build}/logs/${name}.build.log" 2>&1; then
    outcome="stillborn"
    stillborn=$((stillborn + 1))
  elif run_tests "${tests[i]}" "${build}/logs/${name}.test.log"; then
    outcome="SURVIVED"
    survived=$((survived + 1))
    survivors+=("${i}")
    [[ -n "${notes[i]}" ]] || unexplained=$((unexplained + 1))
  else
    outcome="killed"
    killed=$((killed + 1))
  fi
  restore
  detail=""
  [[ "${outcome}" == "killed" ]] &&
    detail=": $(grep -oE '[0-9]+ tests? failed out of [0-9]+' "${build}/logs/${name}.test.log" || echo 'the tests did not run')"
  printf '%-9s %-34s %s:%s (%ss)%s\n' "${outcome}" "${name}" "${files[i]}" "${lines[i]}" "$((SECONDS - t0))" "${detail}" |
    tee -a "${results}"
done

# ---------------------------------------------------------------- report
total=$((killed + survived))
printf '\nmutants.sh: %d of %d mutants killed (score %s%%), %d survived, %d did not build, in %ss\n' \
  "${killed}" "${total}" "$((total > 0 ? 100 * killed / total : 0))" "${survived}" "${stillborn}" \
  "$((SECONDS - started))" | tee -a "${results}"
for i in "${survivors[@]}"; do
  printf 'survivor  %s (%s:%s): %s\n' "${names[i]}" "${files[i]}" "${lines[i]}" \
    "${notes[i]:-NO EXPLANATION: add a test that kills it, or a note: why it is equivalent}" | tee -a "${results}"
done
((unexplained == 0 && stillborn == 0))
