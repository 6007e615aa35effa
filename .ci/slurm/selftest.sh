#!/usr/bin/env bash
# Self-test of the CI Slurm harness: start the cluster, run a 4-task job
# array with sbatch --wait, check every task wrote its file, stop the cluster
# (always, via the EXIT trap).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export SLURM_SCRATCH_DIR="${SLURM_SCRATCH_DIR:-${TMPDIR:-/tmp}/flexdrive-slurm}"
trap 'bash "$here/stop.sh"' EXIT

now_ms() { echo $(($(date +%s%N) / 1000000)); }
secs() { printf '%d.%03d s' "$(($1 / 1000))" "$(($1 % 1000))"; }
t0=$(now_ms)
bash "$here/start.sh"
t_start=$(($(now_ms) - t0))

# one folder per run, so files of an earlier run cannot make this one pass
DIR="$SLURM_SCRATCH_DIR/selftest-$(date +%Y%m%d-%H%M%S)-$$"
mkdir -p "$DIR"
cat >"$DIR/task.sh" <<'JOB'
#!/usr/bin/env bash
set -euo pipefail
printf 'task=%s job=%s host=%s\n' \
  "$SLURM_ARRAY_TASK_ID" "$SLURM_ARRAY_JOB_ID" "$(hostname)" \
  >"$DIR/task-$SLURM_ARRAY_TASK_ID.txt"
JOB

# sbatch --wait polls slurmctld after 2 s, then 8 s, then every 32 s
# (sbatch.c's _job_wait backoff), so it returns at t = 2, 10, 42, 74 ... s:
# these 4 tasks finish in ~7 s and sbatch returns at ~10 s.
t1=$(now_ms)
rc=0
sbatch --wait --array=0-3 --job-name=flexdrive-selftest \
  --chdir="$DIR" --output="$DIR/slurm-%A_%a.out" \
  --export=ALL,DIR="$DIR" "$DIR/task.sh" || rc=$?
t_array=$(($(now_ms) - t1))

fail=0
[[ $rc -eq 0 ]] || { echo "selftest: sbatch --wait exited with $rc" >&2; fail=1; }
for i in 0 1 2 3; do
  f="$DIR/task-$i.txt"
  if [[ -s "$f" ]] && grep -q "^task=$i job=[0-9]* host=" "$f"; then
    cat "$f"
  else
    echo "selftest: $f missing or wrong" >&2
    fail=1
  fi
done
if ((fail)); then
  for f in "$DIR"/slurm-*.out; do
    [[ -f "$f" ]] || continue
    echo "----- $f -----" >&2
    cat "$f" >&2
  done
  echo "selftest: FAILED" >&2
  exit 1
fi
echo "selftest: OK - start.sh $(secs "$t_start"), array job (4 tasks, sbatch --wait) $(secs "$t_array"), total $(secs $(($(now_ms) - t0))) (stop.sh follows)"
