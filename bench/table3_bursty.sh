#!/bin/bash
# Table 3 (kinematic, robust) under bursty loss beside independent loss, in one command:
#   bench/table3_bursty.sh      (env: SCENE, BUILD, JOBS, RUNS, SEED_BASE, BURST to override)
# Sweeps the robust variant over 11 loss rates x 0/1/2 failures x RUNS seeds with the radio
# model as a grid key (independent, gilbert_elliott with a mean burst of BURST steps per link;
# --loss is the mean loss rate under both, docs/radio.md), and writes
# bench/results/kinematic/bursty/{runs.csv,table3.md,...} and bench/results/table3_bursty.md.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-release}
SCENE=${SCENE:-scenes/construction.toml}
JOBS=${JOBS:-2}
RUNS=${RUNS:-100}
SEED_BASE=${SEED_BASE:-1}
BURST=${BURST:-5}
OUT=bench/results/kinematic/bursty
cd "$ROOT"

cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j2 --target cobuild

ARGS="$SCENE --backend kinematic --variant robust --grid radio.model=independent,gilbert_elliott \
--set radio.burst_length=$BURST --loss 0:1:0.1 --failures 0,1,2 --runs $RUNS \
--seed-base $SEED_BASE --jobs $JOBS"
START=$(date +%s)
# shellcheck disable=SC2086
"$BUILD/src/cobuild" sweep $ARGS --out "$OUT" --force --quiet
SECONDS_TAKEN=$(( $(date +%s) - START ))

COMMAND="bench/table3_bursty.sh (cobuild sweep $ARGS), $SECONDS_TAKEN s wall on $(nproc) cores"
/usr/bin/python3 bench/table3_compare.py \
  --title "Table 3 on the kinematic backend (robust): bursty loss (Gilbert-Elliott, mean burst $BURST steps per link) beside independent loss at the same mean loss rate" \
  --sweep "robust=$OUT/runs.csv" --command "$COMMAND" --out bench/results/table3_bursty.md
/usr/bin/python3 - "$OUT/runs.csv" >> bench/results/table3_bursty.md <<'PY'
import collections, csv, sys
# The loss each model actually gave: lost / receptions over the cell's runs.
lost = collections.Counter()
receptions = collections.Counter()
models = []
with open(sys.argv[1], newline="") as f:
    for row in csv.DictReader(f):
        model = row["radio.model"]
        if model not in models:
            models.append(model)
        key = (model, float(row["loss"]))
        lost[key] += int(row["lost"])
        receptions[key] += int(row["receptions"])
print("\n## Measured loss rate (lost / receptions over all runs of the loss rate)\n")
print("| loss (%) | " + " | ".join(models) + " |")
print("|---|" + "---|" * len(models))
for loss in sorted({k[1] for k in receptions}):
    cells = []
    for model in models:
        r = receptions[(model, loss)]
        cells.append("-" if r == 0 else f"{100.0 * lost[(model, loss)] / r:.1f}")
    print(f"| {round(loss * 100)} | " + " | ".join(cells) + " |")
PY
echo "wrote $OUT and bench/results/table3_bursty.md"
