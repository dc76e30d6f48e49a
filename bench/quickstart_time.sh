#!/usr/bin/env bash
# quickstart_time.sh [--rounds N] [--build DIR] [--baseline-build DIR | --keep DIR] [--set KEY=VALUE]...
#                    REVISION:
# the time of the quick start's study, `rmdp run examples/navigation/navigation.toml` (paper scale,
# -j 1, pinned to one core when taskset exists), with this tree's rmdp and with REVISION's,
# interleaved; prints each run's CPU (user + system) and wall seconds, the medians and their ratios
# (docs/performance.md, "Time of the quick start").
#
# REVISION is checked out into a temporary git worktree and its rmdp built there with the build
# type, flags and compiler of this tree's build (ccache serves the objects that did not change
# when CMAKE_CXX_COMPILER_LAUNCHER is set there or ccache is on PATH). Each side runs its own
# tree's experiment file and domain into a fresh folder, so REVISION's quick start is timed as it
# was. --build DIR is this tree's build folder (default build/release, which
# ./scripts/quickstart.sh builds). --keep DIR checks REVISION out and builds it in DIR/<commit>
# and keeps both (a registered git worktree: `git worktree remove` it when done), so that the next
# measurement against that revision builds nothing. --baseline-build DIR takes REVISION's rmdp from
# DIR/bin/rmdp instead of building it (REVISION is still checked out for its experiment file).
# --set KEY=VALUE goes to both `rmdp run`s (the smoke test shrinks the study with it).
set -euo pipefail

rounds=5
build=""
baseline_build=""
keep=""
sets=()
usage() {
  echo "usage: $0 [--rounds N] [--build DIR] [--baseline-build DIR | --keep DIR] [--set KEY=VALUE]... REVISION" >&2
  exit 2
}
while (($#)); do
  case "$1" in
    --rounds) (($# >= 2)) || usage; rounds="$2"; shift 2 ;;
    --build) (($# >= 2)) || usage; build="$2"; shift 2 ;;
    --baseline-build) (($# >= 2)) || usage; baseline_build="$2"; shift 2 ;;
    --keep) (($# >= 2)) || usage; keep="$2"; shift 2 ;;
    --set) (($# >= 2)) || usage; sets+=(--set "$2"); shift 2 ;;
    -*) usage ;;
    *) break ;;
  esac
done
[[ $# -eq 1 ]] || usage
[[ -z "${keep}" || -z "${baseline_build}" ]] || { echo "$0: --keep and --baseline-build exclude each other" >&2; exit 2; }
[[ "${rounds}" =~ ^[1-9][0-9]*$ ]] || { echo "$0: --rounds ${rounds}: expected a positive integer" >&2; exit 2; }
revision="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${build:-${root}/build/release}"
[[ -d "${build}" ]] || { echo "$0: no build folder ${build}" >&2; exit 1; }
build="$(cd "${build}" && pwd)"
new_rmdp="${build}/bin/rmdp"
[[ -x "${new_rmdp}" ]] || { echo "$0: not built: ${new_rmdp} (build the target rmdp)" >&2; exit 1; }

commit="$(git -C "${root}" rev-parse --verify --quiet "${revision}^{commit}")" ||
  { echo "$0: no such revision: ${revision}" >&2; exit 1; }
out="$(mktemp -d)"
if [[ -n "${keep}" ]]; then
  mkdir -p "${keep}"
  before="$(cd "${keep}" && pwd)/${commit}"
  trap 'rm -rf "${out}"' EXIT
else
  before="$(mktemp -d)"
  trap 'git -C "${root}" worktree remove --force "${before}" >/dev/null 2>&1 || rm -rf "${before}"; rm -rf "${out}"' EXIT
fi
if [[ ! -e "${before}/.git" ]]; then
  git -C "${root}" worktree add --detach --force "${before}" "${commit}" >/dev/null 2>&1 ||
    { echo "$0: cannot check out ${revision}" >&2; exit 1; }
fi

if [[ -n "${baseline_build}" ]]; then
  old_rmdp="$(cd "${baseline_build}" && pwd)/bin/rmdp"
else
  # The baseline is built as this tree's build was configured, so that the ratio is the code's.
  cache_value() { sed -n "s/^$1:[A-Z]*=//p" "${build}/CMakeCache.txt"; }
  type="$(cache_value CMAKE_BUILD_TYPE)"
  type="${type:-Release}"
  config=(-DCMAKE_BUILD_TYPE="${type}" -DCMAKE_CXX_COMPILER="$(cache_value CMAKE_CXX_COMPILER)"
    -DCMAKE_CXX_FLAGS="$(cache_value CMAKE_CXX_FLAGS)"
    "-DCMAKE_CXX_FLAGS_${type^^}=$(cache_value "CMAKE_CXX_FLAGS_${type^^}")"
    -DRMDP_SANITIZE="$(cache_value RMDP_SANITIZE)"
    -DRMDP_WARNINGS_AS_ERRORS="$(cache_value RMDP_WARNINGS_AS_ERRORS)" -DRMDP_BUILD_TESTS=OFF -DRMDP_BUILD_EXAMPLES=OFF
    -DRMDP_BUILD_BENCH=OFF)
  launcher="$(cache_value CMAKE_CXX_COMPILER_LAUNCHER)"
  [[ -n "${launcher}" ]] || ! command -v ccache >/dev/null || launcher=ccache
  [[ -z "${launcher}" ]] || config+=(-DCMAKE_CXX_COMPILER_LAUNCHER="${launcher}" -DCMAKE_C_COMPILER_LAUNCHER="${launcher}")
  echo "building rmdp of ${revision} (${type})" >&2
  if ! { cmake -S "${before}" -B "${before}/build/baseline" "${config[@]}" &&
    cmake --build "${before}/build/baseline" -j"$(nproc)" --target rmdp; } >"${out}/build.log" 2>&1; then
    echo "$0: cannot build rmdp of ${revision}:" >&2
    tail -n 40 "${out}/build.log" >&2
    exit 1
  fi
  old_rmdp="${before}/build/baseline/bin/rmdp"
fi
[[ -x "${old_rmdp}" ]] || { echo "$0: not built: ${old_rmdp}" >&2; exit 1; }

pin=()
if command -v taskset >/dev/null; then pin=(taskset -c 0); fi
# One timed study: "CPU WALL" seconds. Bash's own `time`, not /usr/bin/time, which a minimal
# Debian lacks; the CPU time includes the confined compilation processes (children).
study() {
  local tree="$1" program="$2" folder="${out}/study" result TIMEFORMAT='%U %S %R'
  rm -rf "${folder}"
  result="$( { time (cd "${tree}" && "${pin[@]}" "${program}" run examples/navigation/navigation.toml \
    -o "${folder}" -j 1 --no-progress ${sets[@]+"${sets[@]}"} >"${out}/run.log" 2>&1); } 2>&1)" ||
    { echo "$0: the study failed with ${program}:" >&2; tail -n 20 "${out}/run.log" >&2; exit 1; }
  awk '{ printf "%.2f %.2f", $1 + $2, $3 }' <<<"${result}"
}
median() { tr ' ' '\n' | sort -n | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

old_cpu=() old_wall=() new_cpu=() new_wall=()
for ((i = 0; i < rounds; ++i)); do
  times="$(study "${before}" "${old_rmdp}")" || exit 1
  old_cpu+=("${times% *}") old_wall+=("${times#* }")
  times="$(study "${root}" "${new_rmdp}")" || exit 1
  new_cpu+=("${times% *}") new_wall+=("${times#* }")
done
old_cpu_median="$(echo "${old_cpu[*]}" | median)"
new_cpu_median="$(echo "${new_cpu[*]}" | median)"
old_wall_median="$(echo "${old_wall[*]}" | median)"
new_wall_median="$(echo "${new_wall[*]}" | median)"
echo "rmdp of ${revision}: CPU ${old_cpu[*]} (median ${old_cpu_median} s), wall ${old_wall[*]} (median ${old_wall_median} s)"
echo "rmdp of this tree: CPU ${new_cpu[*]} (median ${new_cpu_median} s), wall ${new_wall[*]} (median ${new_wall_median} s)"
# (A study shorter than the timer's resolution counts as 0.01 s.)
awk -v o="${old_cpu_median}" -v n="${new_cpu_median}" -v ow="${old_wall_median}" -v nw="${new_wall_median}" \
  -v r="${revision}" 'function at_least(x) { return x < 0.01 ? 0.01 : x }
  BEGIN { printf "ratio: %.2f (CPU time, this tree / %s), wall %.2f\n", at_least(n) / at_least(o), r, at_least(nw) / at_least(ow) }'
