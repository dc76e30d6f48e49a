#!/usr/bin/env bash
# Quick start: installs the missing Debian packages (scripts/packages.txt), builds rmdp in Release
# into build/release and runs the main example, the paper's study (docs/reproduction.md):
#   rmdp run examples/navigation/navigation.toml -o OUT       every run persisted as it ends
#   rmdp report OUT                                           tidy CSV, CIs, figures in OUT/report
#   rmdp_navigation_claims OUT                                Figures 1, 3, 4 and the paper's claims
#
#   ./scripts/quickstart.sh [-o DIR] [--require CLAIM]... [--window W] [--no-plots] [run flags...]
#
# -o, --output (default results/navigation) is the study's folder for all three; --require and
# --window go to the claims check, --no-plots to the report (--no-figures) and the claims check;
# every other argument goes to `rmdp run` (-j J, --set KEY=VALUE, --new-study, ...). Run again
# after an interruption to resume: finished runs are kept. The exit status is the failing step's:
# 4 when a claim named by --require is not reproduced (docs/cli.md).
# Environment: RMDP_BUILD_ROOT (default <repo>/build) moves the build folder elsewhere.
set -euo pipefail

# The main example: the experiment file and the program that checks it (CMake target).
EXPERIMENT="examples/navigation/navigation.toml"
CLAIMS="navigation/rmdp_navigation_claims"

# shellcheck source=scripts/lib.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
cd "${RMDP_ROOT}"

out="results/navigation"
run_args=()
report_args=()
claims_args=()
while (($#)); do
  case "$1" in
    -o | --output) (($# >= 2)) || rmdp_die "$1 needs a folder"; out="$2"; shift 2 ;;
    --output=*) out="${1#--output=}"; shift ;;
    --out | --out=*) printf '[rmdp] error: --out was renamed -o/--output\n' >&2; exit 2 ;;
    --require | --window)
      (($# >= 2)) || rmdp_die "$1 needs a value"; claims_args+=("$1" "$2"); shift 2 ;;
    --require=* | --window=*) claims_args+=("$1"); shift ;;
    --no-plots) report_args+=(--no-figures); claims_args+=(--no-plots); shift ;;
    *) run_args+=("$1"); shift ;;
  esac
done

release_dir="${RMDP_BUILD_ROOT:-${RMDP_ROOT}/build}/release"
rmdp_program="${release_dir}/bin/rmdp"
claims_program="${release_dir}/examples/${CLAIMS}"

rmdp_ensure_packages

rmdp_log "building ${release_dir} (Release)"
cmake -S "${RMDP_ROOT}" -B "${release_dir}" -DCMAKE_BUILD_TYPE=Release -DRMDP_SANITIZE=OFF \
  -DRMDP_BUILD_EXAMPLES=ON -DRMDP_BUILD_TESTS=OFF -DRMDP_BUILD_BENCH=OFF
cmake --build "${release_dir}" -j"$(nproc)"

for program in "${rmdp_program}" "${claims_program}"; do
  [[ -x "${program}" ]] || rmdp_die "not built: ${program}"
done
run() {
  rmdp_log "running ${1#"${RMDP_ROOT}/"} ${*:2}"
  "$@"
}
# Every core by default (the results do not depend on it), unless the arguments say otherwise.
jobs=()
[[ " ${run_args[*]-} " == *" --jobs"* || " ${run_args[*]-} " == *" -j"* ]] || jobs=(-j "$(nproc)")
run "${rmdp_program}" run "${EXPERIMENT}" -o "${out}" ${jobs[@]+"${jobs[@]}"} ${run_args[@]+"${run_args[@]}"}
run "${rmdp_program}" report "${out}" ${report_args[@]+"${report_args[@]}"}
run "${claims_program}" "${out}" ${claims_args[@]+"${claims_args[@]}"}
