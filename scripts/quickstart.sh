#!/usr/bin/env bash
# Quick start: installs the missing Debian packages (scripts/packages.txt), builds rmdp in Release
# into build/release and runs the main example, passing this script's arguments through to it.
#   ./scripts/quickstart.sh [example arguments...]
# Environment: RMDP_BUILD_ROOT (default <repo>/build) moves the build folder elsewhere.
set -euo pipefail

# The main example: <folder under examples/>/<CMake target>. Switching it is this one line.
MAIN_EXAMPLE="navigation/rmdp_navigation_reproduction"

# shellcheck source=scripts/lib.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
cd "${RMDP_ROOT}"

release_dir="${RMDP_BUILD_ROOT:-${RMDP_ROOT}/build}/release"
example_target="$(basename "${MAIN_EXAMPLE}")"
example_program="${release_dir}/examples/${MAIN_EXAMPLE}"

rmdp_ensure_packages

rmdp_log "building ${release_dir} (Release)"
cmake -S "${RMDP_ROOT}" -B "${release_dir}" -DCMAKE_BUILD_TYPE=Release -DRMDP_SANITIZE=OFF \
  -DRMDP_BUILD_EXAMPLES=ON -DRMDP_BUILD_TESTS=OFF -DRMDP_BUILD_BENCH=OFF
cmake --build "${release_dir}" -j"$(nproc)"

[[ -x "${example_program}" ]] || rmdp_die "the main example was not built: ${example_program} (target ${example_target})"
rmdp_log "running ${example_program#"${RMDP_ROOT}/"} $*"
exec "${example_program}" "$@"
