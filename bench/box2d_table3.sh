#!/bin/bash
# Regenerates the box2d Table 3 results in one command:
#   bench/box2d_table3.sh            (env: SCENE, BUILD, JOBS, RUNS, SEED_BASE to override)
# Builds Release, runs the box2d real-time-factor benchmark (5 repetitions), the no-loss/no-failure
# completion check (100 seeds) and the full box2d Table 3 sweep (11 loss rates x 0/1/2 failures x
# RUNS seeds, robust protocol), and writes bench/results/box2d/{loss0_failures0,table3}/, the
# Figs. 8-10 plots,
# bench/results/box2d/box2d_bench_cpu*.json and bench/results/table3_box2d.md (the paper, the
# kinematic backend and box2d side by side; run bench/table3.sh first for the kinematic columns).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-release}
SCENE=${SCENE:-scenes/construction.toml}
JOBS=${JOBS:-2}
RUNS=${RUNS:-100}
SEED_BASE=${SEED_BASE:-1}
OUT=bench/results/box2d
cd "$ROOT"

cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j2 --target cobuild box2d_bench

# The real-time factor first, on a rested machine, pinned to each core in turn: on this 2-core
# machine one core at a time has run a third slower than the other for hours (the same binary,
# both ways), and an unpinned run lands on either.
for cpu in $(seq 0 $(($(nproc) - 1))); do
  COBUILD_BOX2D_SCENE="$ROOT/$SCENE" taskset -c "$cpu" "$BUILD/bench/box2d_bench" \
    --benchmark_repetitions=5 --benchmark_out="$OUT/box2d_bench_cpu$cpu.json" \
    --benchmark_out_format=json
done

"$BUILD/src/cobuild" sweep "$SCENE" --backend box2d --loss 0 --failures 0 --runs 100 \
  --seed-base "$SEED_BASE" --jobs "$JOBS" --out "$OUT/loss0_failures0" --force
start=$(date +%s)
"$BUILD/src/cobuild" sweep "$SCENE" --backend box2d --loss 0:1:0.1 --failures 0,1,2 \
  --runs "$RUNS" --seed-base "$SEED_BASE" --jobs "$JOBS" --out "$OUT/table3" --force
echo "box2d Table 3 sweep: $(( $(date +%s) - start )) s wall with --jobs $JOBS" \
  > "$OUT/table3/sweep_time.txt"

COMMAND="bench/box2d_table3.sh (cobuild sweep $SCENE --backend box2d --loss 0:1:0.1 --failures 0,1,2 --runs $RUNS --seed-base $SEED_BASE --jobs $JOBS)"
/usr/bin/python3 bench/table3_compare.py --title "Table 3 on the box2d backend, beside the paper and the kinematic backend" \
  --sweep "box2d robust=$OUT/table3/runs.csv" \
  --sweep "kinematic robust=bench/results/kinematic/robust/runs.csv" \
  --command "$COMMAND" --out bench/results/table3_box2d.md
/usr/bin/python3 bench/plot_sweep.py "$OUT/table3/runs.csv" --out "$OUT"

echo "wrote $OUT and bench/results/table3_box2d.md"
