#!/usr/bin/env bash
# One case of the attack regression corpus (tests/security/CMakeLists.txt registers each as the
# CTest test security.<case>). Runs the rmdp program once on the case's input, in a fresh working
# folder, under `timeout` and a virtual-memory ulimit, and checks what must hold for every input:
#
#   - the exit code: EXPECT error = 1 or 2, usage = 2, ok = 0, any = 0, 1 or 2 (never a signal,
#     never killed by the timeout);
#   - standard error matches STDERR (an extended regular expression; with EXPECT any only when the
#     exit code is not 0), does not match STDERR_NOT, and names no internal
#     predicate, module or C++ exception (rmdp_kb_rt, '$rmdp_, rmdp_0, std::bad_alloc, ...);
#   - the wall time is at most LIMIT + 1 s (+ RMDP_SECURITY_SLACK seconds for a loaded machine,
#     default 4);
#   - no escape: the marker file that the case's payload would create does not exist;
#   - nothing half-written: no temporary output (*.tmp-*) is left, and NO_FILE does not exist.
#
# usage: run_case.sh --rmdp RMDP --case NAME --cases DIR --work DIR --expect ok|error|usage|any
#          --limit SECONDS [--stderr REGEX] [--stderr-not REGEX] [--no-file PATH]
#          [--setup FUNCTION] [--check FUNCTION] -- ARG...
# In ARG and in the case's input files, @WORK@ is the working folder, @MARKER@ the escape marker,
# @DATA@ tests/5_applications/cli/data and @DOMAINS@ domains/ (environment: RMDP_SECURITY_CLI_DATA,
# RMDP_SECURITY_DOMAINS). The input is cases/NAME.* copied into the working folder, or what
# the function `setup_NAME` (or --setup) of generate.sh writes there. The last line of output is
# "security.NAME: PASS" or "security.NAME: FAIL: <reasons>" (exit 0 / 1), or "security.NAME:
# SKIPPED" (exit 77) when the setup returns 77 (e.g. a device node needs root).
set -uo pipefail

rmdp="" name="" cases="" work="" expect="" limit="" stderr_re="" stderr_not="" no_file="" setup="" check=""
while (($# > 0)); do
  case "$1" in
    --rmdp) rmdp="$2"; shift 2 ;;
    --case) name="$2"; shift 2 ;;
    --cases) cases="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --expect) expect="$2"; shift 2 ;;
    --limit) limit="$2"; shift 2 ;;
    --stderr) stderr_re="$2"; shift 2 ;;
    --stderr-not) stderr_not="$2"; shift 2 ;;
    --no-file) no_file="$2"; shift 2 ;;
    --setup) setup="$2"; shift 2 ;;
    --check) check="$2"; shift 2 ;;
    --) shift; break ;;
    *) echo "run_case.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -n "${rmdp}" && -n "${name}" && -n "${cases}" && -n "${work}" && -n "${expect}" && -n "${limit}" ]] ||
  { echo "run_case.sh: --rmdp, --case, --cases, --work, --expect and --limit are required" >&2; exit 2; }

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=tests/security/generate.sh
source "${here}/generate.sh"

rm -rf "${work}"
mkdir -p "${work}"
work="$(cd "${work}" && pwd)"
marker="${work}/escaped-marker"
export WORK="${work}" MARKER="${marker}"

# The input: committed small files (with @WORK@ / @MARKER@ substituted) and generated ones.
for f in "${cases}/${name}".*; do
  [[ -e "${f}" ]] || continue
  sed -e "s|@WORK@|${work}|g" -e "s|@MARKER@|${marker}|g" -e "s|@DATA@|${RMDP_SECURITY_CLI_DATA:-}|g" \
    -e "s|@DOMAINS@|${RMDP_SECURITY_DOMAINS:-}|g" "${f}" >"${work}/${f##*/}"
done
setup="${setup:-setup_${name}}"
if declare -F "${setup}" >/dev/null; then
  (cd "${work}" && "${setup}")
  setup_rc=$?
  if ((setup_rc == 77)); then echo "security.${name}: SKIPPED (${setup} cannot prepare it here)"; exit 77; fi
  ((setup_rc == 0)) || { echo "security.${name}: FAIL: the setup ${setup} failed"; exit 1; }
fi

args=()
for a in "$@"; do
  a="${a//@WORK@/${work}}"
  a="${a//@DATA@/${RMDP_SECURITY_CLI_DATA:-}}"
  a="${a//@DOMAINS@/${RMDP_SECURITY_DOMAINS:-}}"
  args+=("${a//@MARKER@/${marker}}")
done

slack="${RMDP_SECURITY_SLACK:-4}"
hard=$((limit + 1 + slack + 10))
start_ns=$(date +%s%N)
# 3 GB of address space: an input that exhausts memory must end with an error, not take the
# machine down. AddressSanitizer reserves terabytes of address space, so a sanitizer build sets
# RMDP_SECURITY_VMEM_KB=0 and the same budget is ASan's: allocations past 3 GB of RSS fail.
vmem="${RMDP_SECURITY_VMEM_KB:-3000000}"
if [[ "${vmem}" == 0 ]]; then
  export ASAN_OPTIONS="${ASAN_OPTIONS:-}:hard_rss_limit_mb=3000:allocator_may_return_null=1"
fi
(
  cd "${work}" || exit 125
  if [[ "${vmem}" != 0 ]]; then ulimit -v "${vmem}"; fi
  exec timeout -s KILL "${hard}" "${rmdp}" "${args[@]}"
) </dev/null >"${work}/.stdout" 2>"${work}/.stderr"
rc=$?
elapsed_ms=$((($(date +%s%N) - start_ns) / 1000000))

failures=()
case "${rc}" in
  137) failures+=("killed after ${hard} s (hang, or SIGKILL)") ;;
  12[4-7]) failures+=("could not run ${rmdp} (exit ${rc})") ;;
  *) if ((rc > 128)); then failures+=("died of signal $((rc - 128))"); fi ;;
esac
if ((rc <= 128)); then
  case "${expect}" in
    ok) ((rc == 0)) || failures+=("exit ${rc}, expected 0") ;;
    error) ((rc == 1 || rc == 2)) || failures+=("exit ${rc}, expected an error (1 or 2)") ;;
    usage) ((rc == 2)) || failures+=("exit ${rc}, expected a usage error (2)") ;;
    any) ((rc <= 2)) || failures+=("exit ${rc}, expected 0, 1 or 2") ;;
    *) failures+=("unknown --expect ${expect}") ;;
  esac
fi
err="$(cat "${work}/.stderr")"
if [[ -n "${stderr_re}" ]] && ! [[ "${expect}" == any && "${rc}" == 0 ]] &&
  ! grep -Eq -- "${stderr_re}" <<<"${err}"; then
  failures+=("stderr does not match /${stderr_re}/")
fi
if [[ -n "${stderr_not}" ]] && grep -Eq -- "${stderr_not}" <<<"${err}"; then
  failures+=("stderr matches /${stderr_not}/")
fi
internal="rmdp_kb_rt|'?\\\$rmdp_|rmdp_[0-9]|std::bad_alloc|bad_alloc|vector::reserve|Resource temporarily unavailable|FATAL ERROR|Too many stacked|terminate called|AddressSanitizer|runtime error:"
if grep -Eq -- "${internal}" <<<"${err}"; then
  failures+=("stderr names an internal: $(grep -Eo -- "${internal}" <<<"${err}" | head -n1)")
fi
if ((elapsed_ms > (limit + 1 + slack) * 1000)); then
  failures+=("took ${elapsed_ms} ms, limit ${limit} s + 1 s (+ ${slack} s slack)")
fi
[[ ! -e "${marker}" ]] || failures+=("ESCAPE: the payload created ${marker}")
leftovers="$(find "${work}" -name '*.tmp-*' 2>/dev/null | head -n3)"
[[ -z "${leftovers}" ]] || failures+=("temporary files left: ${leftovers//$'\n'/ }")
if [[ -n "${no_file}" && ( -e "${work}/${no_file}" || -L "${work}/${no_file}" ) ]]; then
  failures+=("${no_file} exists (half-written or unwanted output)")
fi
check="${check:-check_${name}}"
if declare -F "${check}" >/dev/null; then
  reason="$(cd "${work}" && "${check}" "${rc}" 2>&1)" || failures+=("${reason:-the check ${check} failed}")
fi

printf 'rmdp'
printf ' %q' "${args[@]}"
printf '\n--- exit %s after %s ms\n--- stdout (first 20 lines)\n' "${rc}" "${elapsed_ms}"
head -n 20 "${work}/.stdout"
printf -- '--- stderr (first 20 lines)\n'
head -n 20 "${work}/.stderr" | cut -c1-400
printf -- '---\n'
if ((${#failures[@]} == 0)); then
  echo "security.${name}: PASS (expect ${expect}, exit ${rc}, ${elapsed_ms} ms)"
  # Generated inputs can be large: keep the folder only when the case fails.
  rm -rf "${work}"
  exit 0
fi
printf 'security.%s: FAIL: %s\n' "${name}" "$(IFS=';'; echo "${failures[*]}")"
exit 1
