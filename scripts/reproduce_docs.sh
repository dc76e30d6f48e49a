#!/usr/bin/env bash
# The numbers and figures of the docs, produced by the code (docs/reproduction.md, "How the
# numbers are made"):
#
#   ./scripts/reproduce_docs.sh [--check] [--build DIR] [--jobs J] [--work DIR]
#
#   1. rmdp run examples/navigation/navigation.toml (paper scale) and rmdp_navigation_claims on it:
#      the fragments reproduction-* and Figures 1, 3 and 4;
#   2. when examples/navigation/sensitivity.toml exists, the same for it: the fragments
#      sensitivity-*;
#   3. splices every fragment into the markdown files (README.md, docs/*.md) that hold its markers
#      (scripts/splice_fragments.py) and copies the figures to docs/img/reproduction_*.png.
#
# --check writes nothing into the source tree: it exits 1 with a unified diff of each doc that
# differs and the names of the figures that differ (byte for byte), 0 when all are as the code
# produces them. --build DIR takes the rmdp and rmdp_navigation_claims of that build folder as
# they are; without it build/release is configured and built (Release, as ./scripts/quickstart.sh
# does). --jobs J (default: every core) changes only the wall time. --work DIR keeps the studies in
# DIR (default: a temporary folder, removed at the end); the runs of a study found there are not
# run again (rmdp run resumes), so reuse DIR only while the code is unchanged.
# Environment: RMDP_BUILD_ROOT (default <repo>/build) moves build/release elsewhere.
set -euo pipefail

# shellcheck source=scripts/lib.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
cd "${RMDP_ROOT}"

# What is generated: the studies (experiment file, folder below the work folder) in order, and the
# figures of the first one's claims check that the docs show.
STUDIES=("examples/navigation/navigation.toml:navigation" "examples/navigation/sensitivity.toml:sensitivity")
FIGURES=(figure1 figure3_return figure3_cumulative figure4)
FIGURE_DIR="docs/img"

check=0
build=""
jobs="$(nproc)"
work=""
usage() { printf 'usage: %s [--check] [--build DIR] [--jobs J] [--work DIR]\n' "$0" >&2; exit 2; }
while (($#)); do
  case "$1" in
    --check) check=1; shift ;;
    --build) (($# >= 2)) || usage; build="$2"; shift 2 ;;
    --jobs | -j) (($# >= 2)) || usage; jobs="$2"; shift 2 ;;
    --work) (($# >= 2)) || usage; work="$2"; shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//'; exit 0 ;;
    *) printf '%s: unknown argument %s\n' "$0" "$1" >&2; usage ;;
  esac
done
[[ "${jobs}" =~ ^[1-9][0-9]*$ ]] || { printf '%s: --jobs %s: expected a positive integer\n' "$0" "${jobs}" >&2; exit 2; }

if [[ -z "${build}" ]]; then
  build="${RMDP_BUILD_ROOT:-${RMDP_ROOT}/build}/release"
  rmdp_log "building rmdp and rmdp_navigation_claims in ${build} (Release)"
  cmake -S "${RMDP_ROOT}" -B "${build}" -DCMAKE_BUILD_TYPE=Release -DRMDP_SANITIZE=OFF \
    -DRMDP_BUILD_EXAMPLES=ON -DRMDP_BUILD_TESTS=OFF -DRMDP_BUILD_BENCH=OFF >/dev/null
  cmake --build "${build}" -j"$(nproc)" --target rmdp rmdp_navigation_claims
fi
rmdp_program="$(cd "${build}" && pwd)/bin/rmdp"
claims_program="$(cd "${build}" && pwd)/examples/navigation/rmdp_navigation_claims"
for program in "${rmdp_program}" "${claims_program}"; do
  [[ -x "${program}" ]] || rmdp_die "not built: ${program} (build the targets rmdp and rmdp_navigation_claims)"
done

if [[ -z "${work}" ]]; then
  work="$(mktemp -d "${TMPDIR:-/tmp}/rmdp-reproduce-docs.XXXXXX")"
  trap 'rm -rf "${work}"' EXIT
else
  mkdir -p "${work}"
fi

fragments=()
for study in "${STUDIES[@]}"; do
  experiment="${study%%:*}"
  out="${work}/${study##*:}"
  [[ -f "${experiment}" ]] || { rmdp_log "no ${experiment}: skipped"; continue; }
  rmdp_log "running ${experiment} into ${out}"
  "${rmdp_program}" run "${experiment}" -o "${out}" -j "${jobs}" --no-progress
  rmdp_log "checking the claims on ${out}"
  "${claims_program}" "${out}" -o "${out}/claims" >"${out}/claims.log" ||
    { cat "${out}/claims.log" >&2; rmdp_die "rmdp_navigation_claims ${out} failed"; }
  [[ -f "${out}/claims/fragments.md" ]] ||
    rmdp_die "rmdp_navigation_claims wrote no ${out}/claims/fragments.md"
  fragments+=(--fragments "${out}/claims/fragments.md")
done

mapfile -t docs < <(find README.md docs -name '*.md' | LC_ALL=C sort)
hint="run ./scripts/reproduce_docs.sh without --check to write them (then review and commit the change)"
figures_from="${work}/navigation/claims"
if ((check)); then
  status=0
  python3 scripts/splice_fragments.py --check --root "${RMDP_ROOT}" "${fragments[@]}" "${docs[@]}" || status=1
  differing=()
  for figure in "${FIGURES[@]}"; do
    cmp -s "${figures_from}/${figure}.png" "${FIGURE_DIR}/reproduction_${figure}.png" ||
      differing+=("${FIGURE_DIR}/reproduction_${figure}.png")
  done
  if ((${#differing[@]})); then
    printf 'figures that differ from what the code draws: %s\n' "${differing[*]}"
    status=1
  fi
  if ((status)); then
    printf 'reproduce_docs.sh: the docs differ from what the code produces: %s\n' "${hint}"
    exit 1
  fi
  printf 'reproduce_docs.sh: the generated tables and %d figures are as the code produces them\n' "${#FIGURES[@]}"
  exit 0
fi
python3 scripts/splice_fragments.py --root "${RMDP_ROOT}" "${fragments[@]}" "${docs[@]}"
for figure in "${FIGURES[@]}"; do
  target="${FIGURE_DIR}/reproduction_${figure}.png"
  if ! cmp -s "${figures_from}/${figure}.png" "${target}"; then
    cp "${figures_from}/${figure}.png" "${target}.tmp" && mv "${target}.tmp" "${target}"
    printf '%s: written\n' "${target}"
  fi
done
rmdp_log "done: review the change with git diff"
