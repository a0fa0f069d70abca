#!/bin/bash
# The scaling series (issue 21, item 4) in one command:
#   bench/scaling.sh  (env: BUILD, BACKENDS, SIZES, RANGE, REPS, STEPS_KINEMATIC, STEPS_BOX2D,
#                      TIMEOUT)
# For each team size in SIZES, `cobuild generate` writes the scene (the construction mission
# grown: blocks N/10, N/5, N/10 of kinds A, B, C, N/25+1 sites, radios that reach RANGE m), and
# bench/scaling_bench runs it on each backend of BACKENDS (default "kinematic box2d"), REPS
# missions each, at most the size's number of steps from STEPS_KINEMATIC / STEPS_BOX2D (one
# number per size, in SIZES' order); a size and backend whose missions take more than TIMEOUT s
# in all (setup included) is stopped and listed as not measured. Then bench/scaling.py writes
# bench/results/scaling.md (time per step by part, medians, and each part's growth exponent) and
# bench/results/scaling.png, with the backends run (one backend's half of a committed series is
# merged into it by hand).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-release}
BACKENDS=${BACKENDS:-"kinematic box2d"}
SIZES=${SIZES:-"10 30 100 300 1000"}
RANGE=${RANGE:-10}
REPS=${REPS:-3}
STEPS_KINEMATIC=${STEPS_KINEMATIC:-"20 20 20 20 20"}
STEPS_BOX2D=${STEPS_BOX2D:-"10 10 10 10 10"}
TIMEOUT=${TIMEOUT:-600}
OUT=bench/results/scaling
cd "$ROOT"

cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j2 --target cobuild scaling_bench

read -r -a sizes <<< "$SIZES"
read -r -a steps_kinematic <<< "$STEPS_KINEMATIC"
read -r -a steps_box2d <<< "$STEPS_BOX2D"
if [ "${#steps_kinematic[@]}" -ne "${#sizes[@]}" ] || [ "${#steps_box2d[@]}" -ne "${#sizes[@]}" ]; then
  echo "scaling.sh: STEPS_KINEMATIC and STEPS_BOX2D need one number per size of SIZES" >&2
  exit 2
fi
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
for i in "${!sizes[@]}"; do
  n=${sizes[$i]}
  scene="$WORK/team$n.toml"
  "$BUILD/src/cobuild" generate --robots "$n" --blocks "$((n / 10 > 0 ? n / 10 : 1)),$((n / 5 > 0 ? n / 5 : 1)),$((n / 10 > 0 ? n / 10 : 1))" \
    --sites "$((n / 25 + 1))" --range "$RANGE" --name "team$n" --out "$scene" > /dev/null
  for backend in $BACKENDS; do
    if [ "$backend" = kinematic ]; then steps=${steps_kinematic[$i]}; else steps=${steps_box2d[$i]}; fi
    echo "scaling.sh: $n robots, $backend, $REPS x $steps steps" >&2
    status=0
    COBUILD_SCALING_SCENES="$scene" COBUILD_SCALING_STEPS="$steps" timeout "$TIMEOUT" \
      "$BUILD/bench/scaling_bench" --benchmark_filter="^Scaling/$backend/" \
      --benchmark_repetitions="$REPS" --benchmark_out="$WORK/$backend-$n.json" \
      --benchmark_out_format=json > /dev/null || status=$?
    if [ "$status" -eq 124 ]; then
      echo "$backend $n $REPS $steps $TIMEOUT" >> "$WORK/timeouts.txt"
      rm -f "$WORK/$backend-$n.json"
    elif [ "$status" -ne 0 ]; then
      echo "scaling.sh: scaling_bench failed ($status) on $n robots, $backend" >&2
      exit 1
    fi
  done
done

COMMAND="BACKENDS=\"$BACKENDS\" SIZES=\"$SIZES\" RANGE=$RANGE REPS=$REPS STEPS_KINEMATIC=\"$STEPS_KINEMATIC\" STEPS_BOX2D=\"$STEPS_BOX2D\" TIMEOUT=$TIMEOUT bench/scaling.sh"
touch "$WORK/timeouts.txt"
/usr/bin/python3 bench/scaling.py "$WORK"/*.json --timeouts "$WORK/timeouts.txt" \
  --command "$COMMAND" --range "$RANGE" --commit "$(git rev-parse --short HEAD)" --out "$OUT"
