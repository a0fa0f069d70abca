#!/bin/bash
# The committed torture run (issue 20, item 4) in one command:
#   bench/torture.sh          (env: BUILD, JOBS, MISSIONS, SEED, BOX2D_EVERY to override)
# Builds Release, runs `cobuild torture` (random missions, radio and fault models, safety checked
# every step, liveness where feasible with loss <= 0.3) and writes bench/results/torture.md with
# the summary, the command and the wall time; failures (shrunk) go to bench/results/torture/.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-release}
JOBS=${JOBS:-2}
MISSIONS=${MISSIONS:-100000}
SEED=${SEED:-1}
BOX2D_EVERY=${BOX2D_EVERY:-1000}
OUT=bench/results/torture
SUMMARY=$(mktemp)
trap 'rm -f "$SUMMARY"' EXIT
cd "$ROOT"

cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j2 --target cobuild

rm -rf "$OUT"
ARGS="--missions $MISSIONS --seed $SEED --jobs $JOBS --box2d-every $BOX2D_EVERY --shrink 20 --keep 30 --out $OUT"
set +e
# shellcheck disable=SC2086
"$BUILD/src/cobuild" torture $ARGS > "$SUMMARY"
STATUS=$?
set -e
{
  echo "# Randomized torture"
  echo
  echo "Made by: \`bench/torture.sh\` (\`cobuild torture $ARGS\`), exit status $STATUS, on"
  echo "$(nproc) cores ($(uname -m)), $(date -u +%Y-%m-%d)."
  echo
  echo "Every mission is a generated scene file (docs/torture.md) loaded by the normal loader and"
  echo "run on the kinematic backend with the safety invariants checked after every step; every"
  echo "${BOX2D_EVERY}th mission also runs as a small world (<= 4 robots, <= 2 objects) on box2d,"
  echo "whose violations are reported only (issue 18). Liveness is checked where the mission stays"
  echo "feasible, the mean loss is at most 0.3 and, under the distance model, the range reaches across"
  echo "the arena: it must complete within its step budget (100 + 60 per task). The first 30 failures"
  echo "(the first 20 shrunk) to minimal scenes with the command that reproduces each, are in"
  echo "bench/results/torture/."
  echo
  echo '```'
  grep -v '^          cobuild run\|FAILURE' "$SUMMARY"
  echo '```'
  echo
  echo "## Liveness failures by class"
  echo
  echo "Each liveness failure is rerun with 4 times its budget (docs/torture.md) and classified by"
  echo "what it takes to complete; the counts are the summary's \`liveness\` line. What each class"
  echo "is made of, from reading the traces of the failures of the first 4000 missions of seed 1"
  echo "(15: slow 8, stuck_radio 4, stuck_crashes 2, stuck 1) and the written ones here:"
  echo
  echo "- **slow** (completes within 4 budgets): the budget formula. 100 + 60 steps per task"
  echo "  does not grow with the work per robot: most complete a few steps late (222 of 220, 343 of"
  echo "  340, 468 of 460, 525 of 460), the rest are many tasks for few robots after crashes or under"
  echo "  loss (10 tasks, 4 robots: 1424 of 700). No protocol defect was found in the 8 read; they are"
  echo "  missions the protocol is slow on, not missions it cannot finish."
  echo "- **stuck_radio** (completes only with a perfect radio): delay of up to 4 steps with"
  echo "  duplication at zero loss (missions 3388, 803) and bursty loss of 0.2-0.25 with bursts of"
  echo "  8-10 steps (2864, 1380), two of them with most of the team crashed (803: 4 of 5 robots,"
  echo "  1380: 6 of 8). Not traced to a root cause in this work: open protocol work (the robust"
  echo "  variant under loss is issue 17's)."
  echo "- **stuck_crashes** and **stuck** (no completion even with a perfect radio): a protocol"
  echo "  deadlock that remains (the one such failure of the first 4000 missions read to its cause;"
  echo "  the others of these classes are counted, not read): a coalition waiting on a dependency"
  echo "  that needs its own robots"
  echo "  (mission 3503: the two-robot push 5 waits softly on the three-robot push 1, the three"
  echo "  armed survivors are the auctioneer of push 1 and the two robots of push 5;"
  echo "  release_for_blocking_dependency releases one member at a time, but push 1 needs the leader"
  echo "  as well, so neither coalition ever forms). Not fixed: it needs the leader to give its"
  echo "  coalition up when the dependency needs more robots than are free."
  echo
  echo "Fixed before this run (each with a unit test in tests/coord or tests/sim): the generator's"
  echo "finders had no camera (\"eye\" is not the backends' blob_finder, so no block was ever sighted"
  echo "after its find and a half-pushed block was lost to every later joiner; 157 of the 202"
  echo "failures of the first 4000 missions), liveness was asked of distance radios whose range"
  echo "could split the team, and a lone executor of a task waiting on a free dependency cancelled"
  echo "and re-took it forever (the livelock of 21 missions stuck with a perfect radio and no crash)."
  echo
  echo "## Failures"
  echo
  echo '```'
  grep 'FAILURE' "$SUMMARY" | cut -c1-300 | head -60 || true
  echo '```'
} > bench/results/torture.md
echo "wrote bench/results/torture.md (exit status $STATUS)"
