#!/usr/bin/env bash
# The README's Slurm job array for `drivetrain lifetime`, run as written on a
# single-node Slurm cluster: a 4-task array of a short lifetime set, the
# merge of its shards, and the comparison with a single-process run of the
# same set (every number to 1e-12 relative: two processes may differ in the
# last bit of the SIMD kernels' sums). Fails loudly if the daemons cannot
# start or any step fails. Usage: lifetime-array.sh PATH/TO/drivetrain
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
[[ -x "$bin" ]] || { echo "lifetime-array: $1 is not an executable" >&2; exit 1; }
export SLURM_SCRATCH_DIR="${SLURM_SCRATCH_DIR:-${TMPDIR:-/tmp}/flexdrive-slurm}"
trap 'bash "$here/stop.sh"' EXIT
bash "$here/start.sh"

work="$SLURM_SCRATCH_DIR/lifetime-$(date +%Y%m%d-%H%M%S)-$$"
mkdir -p "$work/bin"
ln -s "$bin" "$work/bin/drivetrain"
# the job script exactly as the README shows it
sed -n '/<!-- slurm-lifetime:begin -->/,/<!-- slurm-lifetime:end -->/p' "$repo/README.md" \
  | sed '1,2d;$d' | sed '$d' >"$work/lifetime.sbatch"
grep -q '^#SBATCH --array' "$work/lifetime.sbatch" \
  || { echo "lifetime-array: no job script between the README's markers" >&2; exit 1; }

# a short set: 2 wind bins x 2 seeds x 1 s; --array and --cpus-per-task on
# the command line override the script's directives (4 tasks, 2 at a time)
set_args=(--wind 8,14 --seeds 2 --duration 1 --skip 0.5)
t0=$SECONDS
rc=0
(cd "$work" && PATH="$work/bin:$PATH" sbatch --wait --array=0-3 --cpus-per-task=1 \
  --output="$work/slurm-%A_%a.out" --export=ALL "$work/lifetime.sbatch" "${set_args[@]}") || rc=$?
if ((rc != 0)); then
  for f in "$work"/slurm-*.out; do echo "----- $f" >&2; cat "$f" >&2; done
  echo "lifetime-array: the job array failed (sbatch exit $rc)" >&2
  exit 1
fi
echo "lifetime-array: 4-task array done in $((SECONDS - t0)) s"
(cd "$work" && "$bin" lifetime merge shard-0 shard-1 shard-2 shard-3 --out merged --json >/dev/null)
"$bin" lifetime "${set_args[@]}" --jobs 1 --quiet --json --out "$work/single" >/dev/null
python3 - "$work/merged/lifetime.json" "$work/single/lifetime.json" <<'PY'
import json, sys
def close(a, b, at):
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), at
        for k in a: close(a[k], b[k], f"{at}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), at
        for i, (x, y) in enumerate(zip(a, b)): close(x, y, f"{at}[{i}]")
    elif isinstance(a, (int, float)) and not isinstance(a, bool):
        assert abs(a - b) <= 1e-12 * max(abs(a), abs(b)), f"{at}: {a} vs {b}"
    else:
        assert a == b, f"{at}: {a!r} vs {b!r}"
a, b = (json.load(open(p)) for p in sys.argv[1:3])
close(a, b, "lifetime")
n = len(a["components"])
print(f"lifetime-array: merged shards equal the single-process run ({n} components, {a['lifetime']['cases']} cases)")
PY
