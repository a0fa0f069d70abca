#!/usr/bin/env bash
# The fuzz targets run longer than CI's budget: SECONDS per target (default 600), on the committed
# corpus, with the figures written to bench/results/fuzz.md. Needs the fuzz build (clang):
#   bash bench/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-600}"
bash run.sh build fuzz >/dev/null
results="$(bash tests/fuzz/run_fuzz.sh build/fuzz/tests/fuzz "$seconds")"
echo "$results"
{
  echo "# Fuzzing (issue 20, item 2)"
  echo
  echo "\`bash bench/fuzz.sh $seconds\` on $(date -u +%Y-%m-%d), $(nproc) cores, clang $(clang++ -dumpversion)"
  echo "(libFuzzer, ASan+UBSan, one process per target, committed corpus as the start):"
  echo
  echo "$results" | sed 's/^/- /'
} > bench/results/fuzz.md
