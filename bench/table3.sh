#!/bin/bash
# Regenerates the kinematic Table 3 results in one command:
#   bench/table3.sh            (env: SCENE, BUILD, JOBS, RUNS, SEED_BASE to override)
# Builds Release, sweeps both protocol variants (11 loss rates x 0/1/2 failures x RUNS seeds),
# and writes bench/results/kinematic/{robust,paper}/{runs.csv,table3.md}, the Figs. 8-10 plots
# bench/results/kinematic/fig{8,9,10}_*.png, bench/results/table3_kinematic.md (ours beside the
# paper's) and the sweep benchmark's timing bench/results/kinematic/sweep_bench.json.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-release}
SCENE=${SCENE:-scenes/construction.toml}
JOBS=${JOBS:-2}
RUNS=${RUNS:-100}
SEED_BASE=${SEED_BASE:-1}
OUT=bench/results/kinematic
cd "$ROOT"

cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j2 --target cobuild sweep_bench

for variant in robust paper; do
  "$BUILD/src/cobuild" sweep "$SCENE" --backend kinematic --variant "$variant" \
    --loss 0:1:0.1 --failures 0,1,2 --runs "$RUNS" --seed-base "$SEED_BASE" --jobs "$JOBS" \
    --out "$OUT/$variant" --force
done

COMMAND="bench/table3.sh (cobuild sweep $SCENE --backend kinematic --variant robust|paper --loss 0:1:0.1 --failures 0,1,2 --runs $RUNS --seed-base $SEED_BASE --jobs $JOBS)"
/usr/bin/python3 bench/table3_compare.py --title "Table 3 on the kinematic backend, beside the paper" \
  --sweep "robust=$OUT/robust/runs.csv" --sweep "paper-variant=$OUT/paper/runs.csv" \
  --command "$COMMAND" --out bench/results/table3_kinematic.md
/usr/bin/python3 bench/plot_sweep.py "$OUT/robust/runs.csv" "$OUT/paper/runs.csv" --out "$OUT"

COBUILD_SWEEP_SCENE="$ROOT/$SCENE" "$BUILD/bench/sweep_bench" \
  --benchmark_out="$OUT/sweep_bench.json" --benchmark_out_format=json
echo "wrote $OUT and bench/results/table3_kinematic.md"
