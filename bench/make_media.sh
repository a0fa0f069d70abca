#!/bin/bash
# Regenerates the README images from the paper's construction mission in physics:
#   bench/make_media.sh      (env: BUILD, SCENE, BACKEND, LOSS, FAILURES, SEED, STEP, FPS to override)
# Runs `cobuild run` once with --video and --frames, keeps the frame at simulated second STEP as
# bench/results/media/construction_frame.png and the run's timeline as
# bench/results/media/construction_timeline.png. Headless: DISPLAY is not needed (and unset).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-release}
SCENE=${SCENE:-scenes/construction.toml}
BACKEND=${BACKEND:-box2d}
LOSS=${LOSS:-0.2}
FAILURES=${FAILURES:-1}
SEED=${SEED:-5}  # a run whose crashed robot was a coalition leader, and the team recovered
STEP=${STEP:-40}
FPS=${FPS:-2}
OUT=bench/results/media
cd "$ROOT"

cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j2 --target cobuild

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$OUT"
env -u DISPLAY "$BUILD/src/cobuild" run "$SCENE" --backend "$BACKEND" --loss "$LOSS" \
  --failures "$FAILURES" --seed "$SEED" --fps "$FPS" \
  --video "$work/construction.mp4" --frames "$work/frames" | tee "$work/summary.txt"

frame=$(printf 'frame_%06d.png' "$(awk -v s="$STEP" -v f="$FPS" 'BEGIN { printf "%d", s * f }')")
[ -f "$work/frames/$frame" ] || { echo "make_media.sh: no $frame (the run ended before t = $STEP s)" >&2; exit 1; }
cp "$work/frames/$frame" "$OUT/construction_frame.png"
cp "$work/construction.timeline.png" "$OUT/construction_timeline.png"
{
  echo "# README media: cobuild run $SCENE --backend $BACKEND --loss $LOSS --failures $FAILURES --seed $SEED --fps $FPS"
  echo "# construction_frame.png is $frame (t = $STEP s); regenerate with bench/make_media.sh"
  cat "$work/summary.txt"
} > "$OUT/README.txt"
echo "make_media.sh: wrote $OUT/construction_frame.png, $OUT/construction_timeline.png"
