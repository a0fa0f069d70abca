#!/bin/bash
# The scene suite on both backends: every scenes/suite/*.toml (or SCENES), loss 0, 0.3, 0.6 x
# failures 0, 1 x RUNS seeds from SEED_BASE, robust protocol.
#   bench/suite.sh     (env: SCENES, BUILD, JOBS, RUNS, SEED_BASE, LOSS, FAILURES, OUT, RESULT;
#                       COBUILD=binary skips the build)
# Seeds 1-100 are for tuning, 101-200 for reporting: the default is the report (SEED_BASE=101).
# Writes OUT/<scene>/<backend>/runs.csv and RESULT (default bench/results/suite.md: the table,
# with the command); bench/suite_table.py makes the table from the CSVs. A finished sweep's
# runs.csv is kept, so a rerun after an interruption only sweeps what is missing.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-release}
JOBS=${JOBS:-2}
RUNS=${RUNS:-100}
SEED_BASE=${SEED_BASE:-101}
LOSS=${LOSS:-0,0.3,0.6}
FAILURES=${FAILURES:-0,1}
OUT=${OUT:-$ROOT/build-suite}
RESULT=${RESULT:-bench/results/suite.md}
cd "$ROOT"
read -r -a SCENE_LIST <<< "${SCENES:-$(echo scenes/suite/*.toml)}"

if [ -z "${COBUILD:-}" ]; then
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$BUILD" -j2 --target cobuild > /dev/null
  COBUILD="$BUILD/src/cobuild"
fi

sweeps=()
for scene in "${SCENE_LIST[@]}"; do
  name=$(basename "$scene" .toml)
  for backend in kinematic box2d; do
    dir="$OUT/$name/$backend"
    sweeps+=("$name=$backend=$dir/runs.csv")
    [ -f "$dir/runs.csv" ] && continue
    rm -rf "$dir"
    start=$(date +%s)
    "$COBUILD" sweep "$scene" --backend "$backend" --loss "$LOSS" --failures "$FAILURES" \
      --runs "$RUNS" --seed-base "$SEED_BASE" --jobs "$JOBS" --out "$dir.partial" --resume > /dev/null
    mv "$dir.partial" "$dir"
    echo "suite: $name on $backend: $(( $(date +%s) - start )) s" >&2
  done
done

args=()
for s in "${sweeps[@]}"; do args+=(--sweep "$s"); done
/usr/bin/python3 bench/suite_table.py "${args[@]}" \
  --command "bench/suite.sh (cobuild sweep SCENE --backend kinematic|box2d --loss $LOSS --failures $FAILURES --runs $RUNS --seed-base $SEED_BASE --jobs $JOBS, for each of: ${SCENE_LIST[*]})" \
  --out "$RESULT"
echo "wrote $RESULT"
