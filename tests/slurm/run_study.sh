#!/usr/bin/env bash
# The SLURM end-to-end test (CTest slurm.study; tests/slurm/CMakeLists.txt): a small two-stage
# study (2 tasks of keys_doors, S2L-RL and S2L-RL reusing the other task's policies, 3 runs)
# submitted to the private cluster of scripts/slurm_cluster.sh as job arrays of 3 shards each,
# then merged by `rmdp report`, must equal the same study run in one process byte for byte:
# every file under the two output folders except provenance.json (command, host, date) and the
# SLURM folder (job scripts and logs), which only the SLURM study has.
#
# usage: run_study.sh --rmdp RMDP --cluster SCRIPT --state DIR --domains DIR --work DIR
# Exit 0 pass, 1 fail, 77 skipped (not root, or slurm-wlm / munge missing: the cluster cannot run
# here). The output folders live in a folder whose name holds a space and a quote, so that the
# job scripts' quoting is exercised by the real sbatch and bash. Waits are bounded:
# RMDP_SLURM_STUDY_TIMEOUT seconds (default 600) for the jobs.
set -uo pipefail

rmdp="" cluster="" state="" domains="" work=""
while (($# > 0)); do
  case "$1" in
    --rmdp) rmdp="$2"; shift 2 ;;
    --cluster) cluster="$2"; shift 2 ;;
    --state) state="$2"; shift 2 ;;
    --domains) domains="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    *) echo "run_study.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
timeout_seconds="${RMDP_SLURM_STUDY_TIMEOUT:-600}"

fail() {
  printf 'slurm.study: FAIL: %s\n' "$*"
  exit 1
}
skip() {
  printf 'SKIP: %s\n' "$*"
  exit 77
}

# The same conditions as slurm_cluster.sh start: where the cluster cannot run, neither can this.
((EUID == 0)) || skip "the SLURM test cluster needs root"
for program in munged slurmctld slurmd sbatch squeue; do
  command -v "${program}" >/dev/null 2>&1 || skip "${program} is not installed (slurm-wlm, munge)"
done
"${cluster}" status --state "${state}" >/dev/null 2>&1 ||
  fail "the test cluster in ${state} is not up (it is started by the test slurm.cluster_start)"
eval "$("${cluster}" env --state "${state}")"

rm -rf "${work}"
dir="${work}/study dir 'q'"
mkdir -p "${dir}" || fail "cannot create ${dir}"
experiment="${dir}/slurm_study.toml"
cat >"${experiment}" <<EOF
[experiment]
name = "slurm_study"
seed = 7
runs = 3
episodes = 15
max_steps = 60

[[domain]]
file = '${domains}/keys_doors.rmdp'
tasks = { goal = ["c14", "c24"] }

[[algorithm]]
name = "s2l"
algorithm = "s2l"

[[algorithm]]
name = "s2l_reuse"
algorithm = "s2l"
seed_stream = 1000
transfer = { from = "s2l", tasks = "others" }
EOF

a="${dir}/A"
b="${dir}/B"

# Prints what helps to see why the jobs did not do their work.
diagnose() {
  echo "--- squeue -t all"
  timeout 10 squeue -t all -o '%.12i %.24j %.10T %.20r %.20S %.20e' || true
  for log in "${a}"/slurm/*.out; do
    [[ -f "${log}" ]] || continue
    echo "--- ${log}"
    tail -n 20 "${log}"
  done
}

# The array jobs already known (a cluster kept running may hold an earlier test's): the new ones
# are this test's.
known_jobs="$(timeout 10 squeue -t all -h -r -o '%A' | sort -u)"
new_job_states() {
  timeout 10 squeue -t all -h -r -o '%A %i %T' | while read -r job task state; do
    grep -qx "${job}" <<<"${known_jobs}" || printf '%s %s\n' "${task}" "${state}"
  done
}

echo "== rmdp run --slurm --shards 3 --submit"
timeout 60 "${rmdp}" run "${experiment}" -o "${a}" --slurm --shards 3 --submit ||
  fail "rmdp run --slurm --submit failed (exit $?)"

echo "== waiting (at most ${timeout_seconds} s) for the jobs"
deadline=$((SECONDS + timeout_seconds))
while :; do
  pending="$(timeout 10 squeue -h -o '%i %T' 2>&1)" || fail "squeue failed: ${pending}"
  [[ -z "${pending}" ]] && break
  if ((SECONDS >= deadline)); then
    diagnose
    timeout 10 scancel --user="$(id -un)" || true
    fail "the jobs did not finish in ${timeout_seconds} s"
  fi
  sleep 2
done
echo "jobs done after $((SECONDS - deadline + timeout_seconds)) s"

# Two stages (the reuse part needs the other part's runs), each an array of 3 tasks, each task
# finished with exit code 0.
for stage in 0 1; do
  [[ -f "${a}/slurm/stage${stage}.sbatch" ]] || { diagnose; fail "no job script stage${stage}.sbatch"; }
  for task in 1 2 3; do
    compgen -G "${a}/slurm/stage${stage}-*_${task}.out" >/dev/null ||
      { diagnose; fail "array task ${task} of stage ${stage} left no log"; }
  done
done
[[ -e "${a}/slurm/stage2.sbatch" ]] && fail "a third stage was written for a two-stage study"
tasks="$(new_job_states)"
echo "array tasks of this study: $(tr '\n' ' ' <<<"${tasks}")"
completed="$(grep -c ' COMPLETED$' <<<"${tasks}")"
if ((completed != 6)) || grep -v -q ' COMPLETED$' <<<"${tasks}"; then
  diagnose
  fail "expected 6 completed array tasks (2 stages x 3 shards), got: ${tasks}"
fi

echo "== rmdp report A"
timeout 300 "${rmdp}" report "${a}" || { diagnose; fail "rmdp report on the SLURM study failed (exit $?)"; }
echo "== rmdp run (one process) and rmdp report B"
timeout 600 "${rmdp}" run "${experiment}" -o "${b}" || fail "rmdp run in one process failed (exit $?)"
timeout 300 "${rmdp}" report "${b}" || fail "rmdp report on the one-process study failed (exit $?)"

# The files to compare: relative paths, without provenance and the SLURM folder.
files_of() {
  (cd "$1" && find . -type f ! -name provenance.json ! -path './slurm/*' | LC_ALL=C sort)
}
files_a="$(files_of "${a}")"
files_b="$(files_of "${b}")"
if [[ "${files_a}" != "${files_b}" ]]; then
  diff <(printf '%s\n' "${files_a}") <(printf '%s\n' "${files_b}") | head -n 20
  fail "the SLURM study and the one-process study hold different files"
fi
runs="$(grep -c '^\./runs/[^/]*/run\.json$' <<<"${files_a}")"
((runs == 12)) || fail "expected 12 runs (2 parts x 2 tasks x 3 runs), found ${runs}"
differing=0
while IFS= read -r file; do
  if ! cmp -s "${a}/${file}" "${b}/${file}"; then
    echo "differs: ${file}"
    differing=$((differing + 1))
  fi
done <<<"${files_a}"
((differing == 0)) || fail "${differing} file(s) differ between the SLURM study and the one-process study"
echo "slurm.study: PASS ($(wc -l <<<"${files_a}") files equal byte for byte, ${runs} runs)"
