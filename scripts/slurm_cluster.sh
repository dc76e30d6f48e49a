#!/usr/bin/env bash
# A private single-node SLURM cluster on this host, for the SLURM tests (docs/experiments.md,
# "SLURM"): munged, slurmctld and slurmd, each with its own socket, pid, log and state files inside
# one state folder, so that nothing of the system's /etc/slurm, /etc/munge or /run is used or
# changed.
#
#   scripts/slurm_cluster.sh start|stop|status|env [--state DIR]
#
#   start   generates what is missing (a munge key, slurm.conf from this host's `hostname -s` and
#           the CPUs and memory `slurmd -C` reports), starts the daemons that are not running and
#           waits (at most RMDP_SLURM_WAIT seconds, default 60) until sinfo shows the node idle.
#           Idempotent: a running cluster is left as it is.
#   stop    stops slurmd, slurmctld and munged (TERM, then KILL after 20 s) and removes their pid
#           files; the key, the configuration and the logs stay for inspection.
#   status  prints the daemons' state and sinfo; exit 0 when all run and the node is usable.
#   env     prints the shell line a client needs (eval "$(scripts/slurm_cluster.sh env)"):
#           export SLURM_CONF=DIR/slurm.conf. slurm.conf names the munge socket (AuthInfo), so
#           sbatch, squeue, sinfo and scontrol need nothing else.
#
# DIR defaults to $RMDP_SLURM_STATE, else ${RMDP_BUILD_ROOT:-<repo>/build}/slurm-cluster. The ports
# are RMDP_SLURM_PORT (slurmctld, default 6817) and the next one (slurmd).
#
# Needs root (the daemons run as SlurmUser=root and start jobs as their submitter) and the Debian
# packages slurm-wlm and munge. Without them it exits 77 with a line starting "SKIP:", the code
# CTest is told to read as a skipped test.
set -euo pipefail

root_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
command="${1:-}"
shift || true
state="${RMDP_SLURM_STATE:-${RMDP_BUILD_ROOT:-${root_dir}/build}/slurm-cluster}"
while (($# > 0)); do
  case "$1" in
    --state) state="$2"; shift 2 ;;
    --state=*) state="${1#--state=}"; shift ;;
    *) printf 'slurm_cluster.sh: unknown argument %s\n' "$1" >&2; exit 2 ;;
  esac
done
case "${command}" in
  start | stop | status | env) ;;
  *) printf 'usage: %s start|stop|status|env [--state DIR]\n' "$0" >&2; exit 2 ;;
esac
mkdir -p "${state}"
state="$(cd "${state}" && pwd)"

ctld_port="${RMDP_SLURM_PORT:-6817}"
slurmd_port="$((ctld_port + 1))"
wait_seconds="${RMDP_SLURM_WAIT:-60}"
conf="${state}/slurm.conf"
munge_dir="${state}/munge"
munge_socket="${munge_dir}/munge.socket.2"
slurm_dir="${state}/slurm"
export SLURM_CONF="${conf}"

log() { printf 'slurm_cluster.sh: %s\n' "$*" >&2; }
die() { printf 'slurm_cluster.sh: error: %s\n' "$*" >&2; exit 1; }
skip() { printf 'SKIP: %s\n' "$*"; exit 77; }

if [[ "${command}" == env ]]; then
  printf 'export SLURM_CONF=%q\n' "${conf}"
  exit 0
fi

# --- what this host must offer ---------------------------------------------------------------------
if [[ "${command}" == start ]]; then
  ((EUID == 0)) || skip "a SLURM test cluster needs root (the daemons run as SlurmUser=root)"
  for program in munged munge unmunge slurmctld slurmd sinfo sbatch squeue scontrol; do
    command -v "${program}" >/dev/null 2>&1 ||
      skip "${program} is not installed (Debian packages slurm-wlm and munge, scripts/packages.txt)"
  done
  # A Unix socket path holds at most 107 bytes.
  ((${#munge_socket} < 100)) || die "the state folder ${state} is too deep for a Unix socket path (${munge_socket})"
fi

# --- daemons by pid file -----------------------------------------------------------------------------
pid_file_of() {
  case "$1" in
    munged) printf '%s/munged.pid' "${munge_dir}" ;;
    slurmctld) printf '%s/slurmctld.pid' "${slurm_dir}" ;;
    slurmd) printf '%s/slurmd.pid' "${slurm_dir}" ;;
  esac
}

# The pid of the running daemon $1 of this state folder, or nothing. The pid file alone is not
# trusted: the process must exist and run that program (a pid can be reused after a crash).
# Debian installs the daemons as alternatives (/usr/sbin/slurmd -> slurmd-wlm): both sides are
# compared resolved.
running_pid() {
  local file pid exe program
  file="$(pid_file_of "$1")"
  [[ -s "${file}" ]] || return 0
  pid="$(tr -cd '0-9' <"${file}")"
  [[ -n "${pid}" ]] || return 0
  exe="$(readlink -f "/proc/${pid}/exe" 2>/dev/null || true)"
  program="$(command -v "$1" 2>/dev/null || true)"
  [[ -n "${exe}" && -n "${program}" && "${exe}" == "$(readlink -f "${program}")" ]] && printf '%s' "${pid}"
  return 0
}

stop_daemon() {
  local name="$1" pid waited=0
  pid="$(running_pid "${name}")"
  if [[ -n "${pid}" ]]; then
    kill -TERM "${pid}" 2>/dev/null || true
    while [[ -e "/proc/${pid}" ]] && ((waited < 200)); do
      sleep 0.1
      waited=$((waited + 1))
    done
    if [[ -e "/proc/${pid}" ]]; then
      log "${name} (pid ${pid}) did not stop in 20 s: killing it"
      kill -KILL "${pid}" 2>/dev/null || true
    fi
    log "stopped ${name} (pid ${pid})"
  fi
  rm -f "$(pid_file_of "${name}")"
}

# The node's state as sinfo reports it ("idle", "mixed", "down*", ...), or nothing.
node_state() {
  timeout 10 sinfo -h -N -n "${host}" -o '%T' 2>/dev/null | head -n1 || true
}

host="$(hostname -s)"

if [[ "${command}" == stop ]]; then
  # Jobs first: slurmd's job steps are its children and would outlive it otherwise.
  if [[ -n "$(running_pid slurmctld)" ]]; then
    timeout 10 scancel --full --quiet --user="$(id -un)" 2>/dev/null || true
  fi
  for name in slurmd slurmctld munged; do
    stop_daemon "${name}"
  done
  exit 0
fi

if [[ "${command}" == status ]]; then
  ok=0
  for name in munged slurmctld slurmd; do
    pid="$(running_pid "${name}")"
    if [[ -n "${pid}" ]]; then
      printf '%-10s running (pid %s)\n' "${name}" "${pid}"
    else
      printf '%-10s not running\n' "${name}"
      ok=1
    fi
  done
  if ((ok == 0)); then
    timeout 10 sinfo || ok=1
    case "$(node_state)" in
      idle | mixed | allocated | completing) ;;
      *) ok=1 ;;
    esac
  fi
  exit "${ok}"
fi

# --- start: munge ---------------------------------------------------------------------------------
mkdir -p "${munge_dir}" "${slurm_dir}/state" "${slurm_dir}/spool"
# munged refuses a socket folder that others can write to, or cannot enter (clients connect).
chmod 0755 "${munge_dir}"
key="${munge_dir}/munge.key"
if [[ ! -s "${key}" ]]; then
  if command -v mungekey >/dev/null 2>&1; then
    mungekey --create --keyfile="${key}" --force
  else
    dd if=/dev/urandom of="${key}" bs=1024 count=1 status=none
  fi
  log "generated the munge key ${key}"
fi
chmod 0600 "${key}"

if [[ -z "$(running_pid munged)" ]]; then
  rm -f "${munge_socket}" "${munge_socket}.lock"
  # --force: munged also refuses a key or socket below a group-writable folder (a build folder
  # in a CI checkout may be one); this daemon serves only the test cluster.
  munged --force --socket="${munge_socket}" --key-file="${key}" --pid-file="$(pid_file_of munged)" \
    --log-file="${munge_dir}/munged.log" --seed-file="${munge_dir}/munged.seed" ||
    die "munged did not start (see ${munge_dir}/munged.log)"
  log "started munged (socket ${munge_socket})"
fi
if ! munge -n --socket="${munge_socket}" | unmunge --socket="${munge_socket}" >/dev/null; then
  die "munge credentials do not round-trip through ${munge_socket} (see ${munge_dir}/munged.log)"
fi

# --- start: slurm.conf ------------------------------------------------------------------------------
# The node line is what slurmd measures here (CPUs, sockets, cores, threads, memory), under the
# short host name slurmctld checks itself against; the address is the loopback one, so that the
# cluster does not depend on how this host's name resolves.
hardware="$(slurmd -C | sed -n 's/^NodeName=[^ ]* //p' | head -n1)"
[[ -n "${hardware}" ]] || die "slurmd -C printed no node line"
new_conf="$(
  cat <<EOF
# Generated by scripts/slurm_cluster.sh: a private single-node test cluster.
ClusterName=rmdp-test
SlurmctldHost=${host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=${ctld_port}
SlurmdPort=${slurmd_port}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=${munge_socket}
StateSaveLocation=${slurm_dir}/state
SlurmdSpoolDir=${slurm_dir}/spool
SlurmctldPidFile=$(pid_file_of slurmctld)
SlurmdPidFile=$(pid_file_of slurmd)
SlurmctldLogFile=${slurm_dir}/slurmctld.log
SlurmdLogFile=${slurm_dir}/slurmd.log
PlugStackConfig=${state}/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
# No mail is sent; without this slurmctld logs that the default mail program is missing.
MailProg=/bin/true
ReturnToService=2
# Finished jobs stay visible to squeue -t all / scontrol show job for 10 minutes.
MinJobAge=600
NodeName=${host} NodeAddr=127.0.0.1 ${hardware} State=UNKNOWN
PartitionName=debug Nodes=${host} Default=YES MaxTime=INFINITE State=UP
EOF
)"
: >>"${state}/plugstack.conf"
if [[ ! -f "${conf}" ]] || [[ "$(cat "${conf}")" != "${new_conf}" ]]; then
  if [[ -n "$(running_pid slurmctld)$(running_pid slurmd)" ]]; then
    log "slurm.conf changed: restarting slurmctld and slurmd"
    stop_daemon slurmd
    stop_daemon slurmctld
  fi
  printf '%s\n' "${new_conf}" >"${conf}"
  log "wrote ${conf}"
fi

# --- start: slurmctld and slurmd ------------------------------------------------------------------
if [[ -z "$(running_pid slurmctld)" ]]; then
  # -c: a cold start; no job of an earlier test cluster is recovered.
  slurmctld -c || die "slurmctld did not start (see ${slurm_dir}/slurmctld.log)"
  log "started slurmctld (port ${ctld_port})"
fi
if [[ -z "$(running_pid slurmd)" ]]; then
  slurmd || die "slurmd did not start (see ${slurm_dir}/slurmd.log)"
  log "started slurmd (port ${slurmd_port})"
fi

deadline=$((SECONDS + wait_seconds))
while :; do
  current="$(node_state)"
  case "${current}" in
    idle | mixed | allocated | completing)
      log "node ${host} is ${current}: the cluster is up (SLURM_CONF=${conf})"
      exit 0
      ;;
  esac
  if ((SECONDS >= deadline)); then
    log "node ${host} is '${current:-unknown}' after ${wait_seconds} s, not idle; the logs end:"
    tail -n 15 "${slurm_dir}/slurmctld.log" "${slurm_dir}/slurmd.log" >&2 || true
    die "the cluster did not come up"
  fi
  sleep 1
done
