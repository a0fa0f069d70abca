#!/bin/bash
# Ablation of the robust variant: each robust switch off alone (and the paper-equivalent setting,
# every switch off), swept on one backend, against the robust variant with every switch on.
#   bench/ablation.sh kinematic|box2d    (env: SCENE, BUILD, JOBS, RUNS, LOSS, FAILURES, OUT;
#                                         COBUILD=binary skips the build)
# Writes OUT/<switch>/runs.csv per setting and bench/results/ablation_<backend>.md (the table,
# with the command); bench/ablation_table.py makes the table from the CSVs. A finished setting's
# runs.csv is kept, and an interrupted one resumed, so a rerun only sweeps the missing runs.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BACKEND=${1:?usage: bench/ablation.sh kinematic|box2d}
BUILD=${BUILD:-$ROOT/build-release}
SCENE=${SCENE:-scenes/construction.toml}
JOBS=${JOBS:-2}
RUNS=${RUNS:-100}
LOSS=${LOSS:-0.3:0.9:0.1}
FAILURES=${FAILURES:-0,1,2}
OUT=${OUT:-$ROOT/build-ablation/$BACKEND}
cd "$ROOT"

if [ -z "${COBUILD:-}" ]; then
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$BUILD" -j2 --target cobuild > /dev/null
  COBUILD="$BUILD/src/cobuild"
fi

# Boolean switches are turned off; the counted ones go to the paper's single try. Settings whose
# runs mostly fail (each runs to the step limit) take longest and come last, so an interrupted
# sweep has the close calls first.
SWITCHES=(busy_no_bid rejoin_guard answer_queries_with_completions situation_costs
  relay_dependency_completions focused_queries release_for_blocking_dependency leader_liveness
  release_failed_always resolve_contention stale_evidence_filter open_slots repeat_offers
  sync_as_offer repeat_auction adaptive_timeouts)
COUNTED=(completed_repeats sync_window)
PAPER_COUNT=(1 0)

mkdir -p "$OUT"
sweep() {  # name, then the [agent.robust] lines of the setting
  local name=$1
  shift
  [ -f "$OUT/$name/runs.csv" ] && return 0
  local scene="$OUT/$name.toml"
  cp "$SCENE" "$scene"
  if [ $# -gt 0 ]; then
    printf '\n[agent.robust]  # ablation setting %s\n' "$name" >> "$scene"
    printf '%s\n' "$@" >> "$scene"
  fi
  # An interrupted setting's runs are kept: the sweep resumes them.
  "$COBUILD" sweep "$scene" --backend "$BACKEND" --variant robust --loss "$LOSS" \
    --failures "$FAILURES" --runs "$RUNS" --jobs "$JOBS" --out "$OUT/$name.partial" --resume \
    > /dev/null
  mv "$OUT/$name.partial" "$OUT/$name"
  echo "ablation: $name done" >&2
}

sweep robust
all_off=()
for s in "${SWITCHES[@]}"; do
  sweep "$s" "$s = false"
  all_off+=("$s = false")
done
for i in "${!COUNTED[@]}"; do
  s=${COUNTED[$i]}
  sweep "$s" "$s = ${PAPER_COUNT[$i]}"
  all_off+=("$s = ${PAPER_COUNT[$i]}")
done
sweep paper_equivalent "${all_off[@]}"

COMMAND="BUILD=<release dir> RUNS=$RUNS LOSS=$LOSS FAILURES=$FAILURES bench/ablation.sh $BACKEND"
/usr/bin/python3 bench/ablation_table.py --backend "$BACKEND" --command "$COMMAND" \
  --dir "$OUT" --out "bench/results/ablation_$BACKEND.md"
echo "wrote bench/results/ablation_$BACKEND.md"
