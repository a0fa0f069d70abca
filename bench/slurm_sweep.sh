#!/bin/bash
# A cobuild sweep as a Slurm job array: N array tasks each run one shard (`cobuild sweep
# --shard K/N`), then `cobuild merge` joins them into OUT/merged, byte for byte the runs.csv of
# the same sweep run on one machine.
#
#   bench/slurm_sweep.sh -n N -o OUT [-b COBUILD] [-s "SBATCH ARGS"] [--no-wait] -- SCENE [sweep flags]
#
#   -n N        array tasks (shards)
#   -o OUT      output folder, on a file system every node sees: OUT/shard_K (one per task),
#               OUT/logs (Slurm's output of each task), OUT/merged (the sweep)
#   -b COBUILD  the cobuild program, as the nodes see it (default: build-release/src/cobuild)
#   -s ARGS     more sbatch arguments, e.g. "-p batch --time=02:00:00 --cpus-per-task=4" (give
#               the sweep --jobs to match --cpus-per-task)
#   --no-wait   submit the array and a merge job that depends on it, and return; by default the
#               script waits for the array (sbatch --wait) and merges on this machine
# The sweep flags are `cobuild sweep`'s, without --out and --shard. A task that is requeued or
# rerun resumes its shard (--resume), so a preempted array loses no finished run.
# Example:
#   bench/slurm_sweep.sh -n 20 -o /shared/sweeps/t3 -s "-p batch --time=01:00:00" -- \
#     scenes/construction.toml --backend box2d --loss 0:1:0.1 --failures 0,1,2 --runs 100
set -euo pipefail

# Inside an array task: `slurm_sweep.sh task N OUT COBUILD SCENE flags...`.
if [ "${1:-}" = task ]; then
  shift
  count=$1 out=$2 cobuild=$3
  shift 3
  k=${SLURM_ARRAY_TASK_ID:?not inside a Slurm array task}
  exec "$cobuild" sweep "$@" --shard "$k/$count" --out "$out/shard_$k" --resume --quiet
fi
if [ "${1:-}" = merge ]; then
  shift
  count=$1 out=$2 cobuild=$3
  shards=()
  for k in $(seq 1 "$count"); do shards+=("$out/shard_$k"); done
  exec "$cobuild" merge "${shards[@]}" --out "$out/merged" --force
fi

ROOT=$(cd "$(dirname "$0")/.." && pwd)
count="" out="" cobuild="$ROOT/build-release/src/cobuild" extra="" wait=1
usage() { sed -n '6,14p' "$0" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    -n) count=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    -b) cobuild=$2; shift 2 ;;
    -s) extra=$2; shift 2 ;;
    --no-wait) wait=0; shift ;;
    --) shift; break ;;
    *) usage ;;
  esac
done
[ -n "$count" ] && [ -n "$out" ] && [ $# -ge 1 ] || usage
[[ "$count" =~ ^[1-9][0-9]*$ ]] || { echo "slurm_sweep.sh: -n: expected a positive count" >&2; exit 2; }
[ -x "$cobuild" ] || { echo "slurm_sweep.sh: -b: '$cobuild' is not a program" >&2; exit 2; }
mkdir -p "$out/logs"
out=$(cd "$out" && pwd)
cobuild=$(cd "$(dirname "$cobuild")" && pwd)/$(basename "$cobuild")
self="$ROOT/bench/slurm_sweep.sh"
read -r -a extra_args <<< "$extra"

if [ "$wait" = 1 ]; then
  sbatch --wait --array="1-$count" --job-name=cobuild-sweep --output="$out/logs/shard_%a.log" \
    "${extra_args[@]}" "$self" task "$count" "$out" "$cobuild" "$@" > /dev/null
  bash "$self" merge "$count" "$out" "$cobuild"
else
  array=$(sbatch --parsable --array="1-$count" --job-name=cobuild-sweep \
    --output="$out/logs/shard_%a.log" "${extra_args[@]}" "$self" task "$count" "$out" \
    "$cobuild" "$@")
  merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
    --job-name=cobuild-merge --output="$out/logs/merge.log" "${extra_args[@]}" "$self" merge \
    "$count" "$out" "$cobuild")
  echo "slurm_sweep.sh: array job $array, merge job $merge: the sweep will be in $out/merged"
fi
