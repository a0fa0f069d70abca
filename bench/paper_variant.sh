#!/bin/bash
# The paper variant against the paper's Table 3, and why it falls short where it does:
#   bench/paper_variant.sh     (env: SCENE, BUILD, JOBS, RUNS, TRACE_SEEDS, OUT; COBUILD=binary
#                               skips the build)
# 1. the paper variant with the scene's parameters and with every timeout the paper leaves open
#    doubled and quadrupled (the paper gives no numbers; no setting reaches its 40-60 % cells);
# 2. bench/paper_variant_analysis.py on the traces: one-shot offers, warnings, completions.
# Writes bench/results/paper_variant_sensitivity.md and bench/results/paper_variant_traces.md.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-release}
SCENE=${SCENE:-scenes/construction.toml}
JOBS=${JOBS:-2}
RUNS=${RUNS:-100}
TRACE_SEEDS=${TRACE_SEEDS:-30}
OUT=${OUT:-$ROOT/build-ablation/paper}
cd "$ROOT"
if [ -z "${COBUILD:-}" ]; then
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$BUILD" -j2 --target cobuild > /dev/null
  COBUILD="$BUILD/src/cobuild"
fi
mkdir -p "$OUT"

# name, then [agent] lines (timeouts in steps; the scene's values are coord's defaults)
SETTINGS=(
  "defaults|"
  "timeouts_x2|auction_duration = 4;execution_timeout = 20;auction_timeout = 12;coalition_countdown = 12;leader_countdown = 12;member_timeout = 12;understaffed_timeout = 16;offer_validity = 6"
  "timeouts_x4|auction_duration = 8;execution_timeout = 40;auction_timeout = 24;coalition_countdown = 24;leader_countdown = 24;member_timeout = 24;understaffed_timeout = 32;offer_validity = 12"
  "sync_hold_6|sync_hold = 6"
)
{
  echo "# The paper variant under the timeouts the paper leaves open"
  echo
  echo "Made by: \`bench/paper_variant.sh\` (cobuild sweep SCENE --variant paper --loss 0:0.7:0.1 --failures 0,1 --runs $RUNS --jobs $JOBS, SCENE = $SCENE with the [agent] lines below)."
  echo
  echo "Completed runs out of $RUNS. The paper's Table 3: no failure 100 100 100 100 100 98 59 4, one failure 100 100 100 100 100 95 48 3 (0-70 % loss)."
  echo
  echo "| setting | [agent] lines | failures | 0 % | 10 % | 20 % | 30 % | 40 % | 50 % | 60 % | 70 % |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for entry in "${SETTINGS[@]}"; do
    name=${entry%%|*}
    lines=${entry#*|}
    scene="$OUT/$name.toml"
    # The [agent] table is the scene's last; its keys go right under its header.
    /usr/bin/python3 - "$SCENE" "$scene" "$lines" <<'PY'
import sys
src, dst, extra = sys.argv[1:]
out = []
for line in open(src).read().split("\n"):
    out.append(line)
    if line.strip() == "[agent]":
        out += [l.strip() for l in extra.split(";") if l.strip()]
open(dst, "w").write("\n".join(out))
PY
    rm -rf "$OUT/$name"
    "$COBUILD" sweep "$scene" --backend kinematic --variant paper --loss 0:0.7:0.1 \
      --failures 0,1 --runs "$RUNS" --jobs "$JOBS" --out "$OUT/$name" > "$OUT/$name.log"
    for f in 0 1; do
      row=$(grep "^  $f failure(s)" "$OUT/$name.log" | sed 's/.*loss rate: //; s/ / | /g')
      echo "| $name | ${lines:-(scene)} | $f | $row |"
    done
  done
} > bench/results/paper_variant_sensitivity.md

{
  echo "# The paper variant's traces: where its missions are lost"
  echo
  echo "Made by: \`bench/paper_variant.sh\` (bench/paper_variant_analysis.py $SCENE --seeds $TRACE_SEEDS, no failure)."
  echo
  /usr/bin/python3 bench/paper_variant_analysis.py "$COBUILD" "$SCENE" --seeds "$TRACE_SEEDS"
} > bench/results/paper_variant_traces.md
echo "wrote bench/results/paper_variant_sensitivity.md and bench/results/paper_variant_traces.md"
