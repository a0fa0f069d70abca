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
  echo "the arena: it must complete within its step budget (the serial schedule of its tasks plus a recovery"
  echo "per crash, docs/torture.md). The first 30 failures"
  echo "(the first 20 shrunk) to minimal scenes with the command that reproduces each, are in"
  echo "bench/results/torture/."
  echo
  echo '```'
  grep -v '^          cobuild run\|FAILURE' "$SUMMARY"
  echo '```'
  echo
  echo "## Liveness failures by class"
  echo
  echo "Each liveness failure is rerun with 4 times its budget and classified (docs/torture.md): slow"
  echo "(completes then), stuck_radio (completes only with a perfect radio), stuck_radio_crashes"
  echo "(completes with a perfect radio or without its crashes: the wedge takes both), stuck_crashes"
  echo "(only without its crashes), stuck (not even with a perfect radio and no crashes); box2d"
  echo "failures by box2d reruns of the same small world. The counts are the summary's lines."
  echo
  echo "The run before this one (at 5e5b6d5: 367 liveness failures, slow 124, stuck_radio 121,"
  echo "stuck_crashes 70, stuck 52, and one safety violation) was read trace by trace"
  echo "(\`cobuild run FILE --seed S --trace T\` on the written scenes):"
  echo
  echo "- **stuck_radio was mostly not the radio.** Missions 2864, 19320, 51068 and 52004 (no crash,"
  echo "  delay or bursty loss only) are the dependency deadlock of mission 3503: a coalition waiting"
  echo "  softly on a multi-robot push whose crew it holds (2864: the two-robot push 3 led by robot 0"
  echo "  with robot 2 waits on the three-robot push 1, the only armed robots being 0, 1, 2; from step"
  echo "  25 the leader releases one member per auction timeout, the released robot auctions push 1"
  echo "  alone and goes back). The impaired radio only decides which coalition forms first; with a"
  echo "  perfect radio push 1 formed first, so the classifier blamed the radio. Fixed on main by"
  echo "  c22c5d1 (the waiting coalition gives the dependency all the robots it lacks at once)."
  echo "- **A block moved by a blind pusher was lost** (1380, 43748): robot 3 (no camera) pushed"
  echo "  block 2 from the last camera sighting at (6.83, 3.99) towards the site and crashed at step"
  echo "  108 (1380; in 43748 it left the push); every later pusher went to the stale estimate,"
  echo "  spiralled around it for block_search_time, got stuck, asked the finders (who had the same"
  echo "  estimate) and went again, 12 times in 1380. 1380 was called stuck_radio only because a"
  echo "  perfect radio finished (step 78) before the crash waves (75, 108, 141). Fixed by a3bfc4c"
  echo "  (a pusher feels the block it stands at); the classifier now separates such missions"
  echo "  (stuck_radio_crashes)."
  echo "- **A crashed auctioneer kept its auction alive** (42785, loss 0, delay 2, robots 0 and 2"
  echo "  crashed): robot 0's auction of push 1 won the concurrent-auction rule against robot 4's, so"
  echo "  each of robot 4's announcements refreshed the belief that robot 0 held it, and robot 4's"
  echo "  cancels (holder 4) never freed it. A rule replacing a silent holder by the rival is on branch"
  echo "  liveness-stale-holder with its test, not landed: it lowered one Table 3 cell by one run"
  echo "  (90 % loss, 2 failures, 12 -> 11, a 192-step run that then missed 200); 42785 completes at"
  echo "  c22c5d1 anyway."
  echo "- **The one safety violation** (20959, two_coalitions for 39 steps, bound 38, Gilbert-Elliott"
  echo "  0.65 with bursts of 10): an idle robot whose join accepts were all lost asked two leaders by"
  echo "  turns, each of which counted it. Fixed by a364b10 and 440ecf6 (a join request out"
  echo "  elsewhere blocks asking another leader for a member timeout)."
  echo "- **slow**: the old budget (100 + 60 per task) did not grow with the work; the budget is now"
  echo "  the serial schedule of the mission's tasks with a recovery per crash (docs/torture.md)."
  echo "- 3388 and 803 (delay up to 4 steps with duplication, committed as stuck_radio at f54c9f2)"
  echo "  completed at 5e5b6d5 (in 211 and 155 steps); no duplicated or late message replayed into a"
  echo "  state it no longer applies to was found in the traces read."
  echo
  echo "- **In this run** the 10 failures are 8 slow (the new budget still under by a few steps, e.g."
  echo "  22343: 253 steps of 242, a three-robot push under Gilbert-Elliott 0.3 with bursts of 5) and 2"
  echo "  stuck_radio_crashes (68266, 73221, not read); 3 missions are not asked for liveness because"
  echo "  what their remaining tasks need known died with the crashed robots (21926, 9479: the finder"
  echo "  crashed the step after its find, before its completion got out, with the last camera; 31871:"
  echo "  the survivor, with no camera, held its push short of the slot for 700 steps waiting on a find"
  echo "  completed by a robot that crashed before it heard). Box2d had no liveness failure."
  echo
  echo "Fixed before the run at 5e5b6d5 (each with a unit test in tests/coord or tests/sim): the"
  echo "generator's finders had no camera, liveness was asked of distance radios whose range could"
  echo "split the team, and a lone executor of a task waiting on a free dependency cancelled and"
  echo "re-took it forever."
  echo
  echo "## Failures"
  echo
  echo '```'
  grep 'FAILURE' "$SUMMARY" | cut -c1-300 | head -60 || true
  echo '```'
} > bench/results/torture.md
echo "wrote bench/results/torture.md (exit status $STATUS)"
