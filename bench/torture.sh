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
cd "$ROOT"

cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j2 --target cobuild

rm -rf "$OUT"
ARGS="--missions $MISSIONS --seed $SEED --jobs $JOBS --box2d-every $BOX2D_EVERY --shrink 20 --keep 30 --out $OUT"
set +e
# shellcheck disable=SC2086
"$BUILD/src/cobuild" torture $ARGS > /tmp/cobuild_torture_summary.txt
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
  echo "feasible and the mean loss is at most 0.3: it must complete within its step budget"
  echo "(100 + 60 per task). The first 30 failures (the first 20 shrunk) to minimal scenes with the command"
  echo "that reproduces each, are in bench/results/torture/."
  echo
  echo '```'
  grep -v '^          cobuild run\|FAILURE' /tmp/cobuild_torture_summary.txt
  echo '```'
  echo
  echo "## Failures"
  echo
  echo '```'
  grep 'FAILURE' /tmp/cobuild_torture_summary.txt | cut -c1-300 | head -60 || true
  echo '```'
} > bench/results/torture.md
echo "wrote bench/results/torture.md (exit status $STATUS)"
