# Shared helpers of scripts/test.sh and scripts/quickstart.sh. Source it; do not run it.
# shellcheck shell=bash

RMDP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
RMDP_PACKAGES_FILE="${RMDP_ROOT}/scripts/packages.txt"

rmdp_log() { printf '[rmdp] %s\n' "$*" >&2; }
rmdp_die() { printf '[rmdp] error: %s\n' "$*" >&2; exit 1; }

# The packages of scripts/packages.txt, without comments and blank lines.
rmdp_packages() {
  sed -e 's/#.*//' -e 's/[[:space:]]//g' "${RMDP_PACKAGES_FILE}" | grep -v '^$'
}

# Installs the packages of scripts/packages.txt that dpkg does not report as installed.
# Nothing is run (not even apt-get update) when all are present.
rmdp_ensure_packages() {
  command -v dpkg-query >/dev/null 2>&1 || rmdp_die "dpkg-query not found: these scripts need Debian 12 (or install the packages of scripts/packages.txt by hand)"
  local missing=() pkg status
  while IFS= read -r pkg; do
    status="$(dpkg-query -W -f='${db:Status-Status}' "${pkg}" 2>/dev/null || true)"
    [[ "${status}" == "installed" ]] || missing+=("${pkg}")
  done < <(rmdp_packages)
  if ((${#missing[@]} == 0)); then
    rmdp_log "all $(rmdp_packages | wc -l) required Debian packages are installed"
    return 0
  fi
  local sudo=()
  if [[ "$(id -u)" != 0 ]]; then
    command -v sudo >/dev/null 2>&1 ||
      rmdp_die "missing packages: ${missing[*]}; not root and sudo is not available: run as root or install them by hand"
    sudo=(sudo)
  fi
  rmdp_log "installing missing Debian packages: ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 install -y \
    --no-install-recommends "${missing[@]}"
}

# rmdp_configure_build <build dir> <cmake args...>: configures (reusing an existing cache) and builds.
rmdp_configure_build() {
  local dir="$1"
  shift
  cmake -S "${RMDP_ROOT}" -B "${dir}" "$@"
  cmake --build "${dir}" -j"$(nproc)"
}
