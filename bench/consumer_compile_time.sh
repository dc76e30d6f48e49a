#!/usr/bin/env bash
# consumer_compile_time.sh [--rounds N] REVISION: CPU time (user + system) to compile the package
# consumer (tests/package/consumer/main.cpp) against this tree's public headers and against those
# of REVISION, interleaved, pinned to one core when taskset exists; prints each run, the medians
# and their ratio (docs/performance.md, "Compile time of a program using rmdp").
#
# The consumer is this tree's, compiled against both header sets: the same program, so the ratio
# is the headers' alone. It must compile against REVISION's headers too.
set -euo pipefail

rounds=5
if [[ "${1:-}" == "--rounds" ]]; then
  rounds="$2"
  shift 2
fi
if [[ $# -ne 1 ]]; then
  echo "usage: $0 [--rounds N] REVISION" >&2
  exit 2
fi
revision="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
consumer="${root}/tests/package/consumer/main.cpp"
before="$(mktemp -d)"
trap 'git -C "${root}" worktree remove --force "${before}" >/dev/null 2>&1 || rm -rf "${before}"; rm -f "${before}.errors"' EXIT
git -C "${root}" worktree add --detach --force "${before}" "${revision}" >/dev/null 2>&1 ||
  { echo "$0: cannot check out ${revision}" >&2; exit 1; }

pin=()
if command -v taskset >/dev/null; then pin=(taskset -c 0); fi
errors="${before}.errors"
# Bash's own `time` (the user and system CPU seconds of the compiler), not /usr/bin/time, which a
# minimal Debian lacks.
compile() {
  local include="$1" out TIMEFORMAT='%U %S'
  out="$( { time "${pin[@]}" "${CXX:-g++}" -std=c++20 -O2 -I "${include}" -isystem /usr/include/eigen3 \
    -c "${consumer}" -o /dev/null 2>"${errors}"; } 2>&1)" ||
    { echo "$0: the consumer does not compile against ${include}:" >&2; cat "${errors}" >&2; exit 1; }
  awk '{ printf "%.2f", $1 + $2 }' <<<"${out}"
}
median() { tr ' ' '\n' | sort -n | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

old_times=()
new_times=()
for ((i = 0; i < rounds; ++i)); do
  old_times+=("$(compile "${before}/include")")
  new_times+=("$(compile "${root}/include")")
done
old_median="$(echo "${old_times[*]}" | median)"
new_median="$(echo "${new_times[*]}" | median)"
echo "headers of ${revision}: ${old_times[*]} (median ${old_median} s)"
echo "headers of this tree: ${new_times[*]} (median ${new_median} s)"
awk -v o="${old_median}" -v n="${new_median}" 'BEGIN { printf "ratio: %.2f\n", n / o }'
