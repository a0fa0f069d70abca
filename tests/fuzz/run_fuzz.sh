#!/usr/bin/env bash
# Runs each fuzz target (tests/fuzz) for SECONDS on its committed corpus and regression inputs,
# new inputs going to a scratch folder (the committed corpus is not touched), and prints each
# target's executions and coverage. Exit 1 when a target crashed: its input is in OUT (default
# build/fuzz/artifacts); once fixed, copy it into tests/fuzz/regressions/TARGET/ so ctest runs it.
# With NEW_CORPUS, the new inputs are kept there (NEW_CORPUS/TARGET) instead of a scratch folder.
#   usage: run_fuzz.sh BIN_DIR SECONDS [OUT [NEW_CORPUS]]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="$1"
seconds="$2"
out="${3:-$(dirname "$bin")/../artifacts}"
mkdir -p "$out"
if [ -n "${4:-}" ]; then
  scratch="$4"
  mkdir -p "$scratch"
else
  scratch="$(mktemp -d)"
  trap 'rm -rf "$scratch"' EXIT
fi
status=0
for target in scene_loader cli_args agent_inbox; do
  mkdir -p "$scratch/$target"
  log="$out/$target.log"
  dirs=("$scratch/$target" "$here/corpus/$target")
  [ -d "$here/regressions/$target" ] && dirs+=("$here/regressions/$target")
  if "$bin/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$out/$target-" "${dirs[@]}" >"$log" 2>&1; then
    runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")"
    cov="$(grep -o 'cov: [0-9]*' "$log" | tail -1)"
    ft="$(grep -o 'ft: [0-9]*' "$log" | tail -1)"
    corpus="$(grep -o 'corp: [0-9]*' "$log" | tail -1)"
    echo "fuzz $target: ${runs:-?} executions in ${seconds} s, ${cov:-cov: ?} edges, ${ft:-ft: ?} features, ${corpus:-corp: ?} inputs, no crash"
  else
    echo "fuzz $target: CRASH (log $log; input $out/$target-*)" >&2
    grep -m 5 -E "ERROR|SUMMARY|runtime error|deadly signal|timeout" "$log" >&2 || true
    status=1
  fi
done
exit $status
