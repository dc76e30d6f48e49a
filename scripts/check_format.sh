#!/usr/bin/env bash
# Checks (default) or applies (--fix) clang-format on every tracked C++ file, with the repository's
# .clang-format and clang-format 14 (Debian's clang-format-14): formatting is not a matter of taste
# here, so the test command fails on any file that clang-format would change.
set -euo pipefail
cd "$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
formatter="$(command -v clang-format-14 || command -v clang-format || true)"
[[ -n "${formatter}" ]] || { echo "check_format.sh: clang-format-14 not found (Debian package clang-format-14)" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
if [[ "${1:-}" == "--fix" ]]; then
  "${formatter}" -i "${files[@]}"
  exit 0
fi
if ! "${formatter}" --dry-run -Werror "${files[@]}"; then
  echo "check_format.sh: the files above are not clang-formatted; run scripts/check_format.sh --fix" >&2
  exit 1
fi
echo "check_format.sh: ${#files[@]} files formatted"
