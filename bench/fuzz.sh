#!/usr/bin/env bash
# The fuzz targets run longer than CI's budget: SECONDS per target (default 600), on the committed
# corpus, with the figures written to bench/results/fuzz.md: per target the budget, executions,
# edges and features, crashes, the corpus it ended with and the line coverage of the code under
# test. The coverage is clang's source-based coverage: the fuzz-coverage build (no sanitizer,
# -fprofile-instr-generate -fcoverage-mapping) replays the committed corpus, the regressions and
# every input the run added (libFuzzer -runs=0), then llvm-profdata merges the profile and
# llvm-cov reports the lines of the code under test. Needs clang and llvm-14 (run.sh installs both):
#   bash bench/fuzz.sh [SECONDS]
# FUZZ_PRESET=fuzz-coverage fuzzes with the coverage build itself (no sanitizers, one build
# fewer); the default is the fuzz preset (ASan+UBSan).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-600}"
preset="${FUZZ_PRESET:-fuzz}"
[ "$preset" = fuzz-coverage ] || bash run.sh build "$preset" >/dev/null
bash run.sh build fuzz-coverage >/dev/null
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
results="$(LLVM_PROFILE_FILE="$work/fuzzing-%p.profraw" bash tests/fuzz/run_fuzz.sh "build/$preset/tests/fuzz" "$seconds" "build/$preset/artifacts" "$work/new")"
echo "$results"

# The code under test of each target (its own harness excluded): the report rows whose file
# matches (llvm-cov shows the paths with or without a leading ../..).
under_test() {
  case "$1" in
    scene_loader) echo '(^|/)src/scene[a-z_]*[.](cpp|hpp)$' ;;
    cli_args) echo '(^|/)src/cli[a-z_]*[.](cpp|hpp)$' ;;
    agent_inbox) echo '(^|/)coord/src/[a-z_]*[.](cpp|hpp)$' ;;
  esac
}
what() {
  case "$1" in
    scene_loader) echo "the scene loader (src/scene*.cpp, .hpp)" ;;
    cli_args) echo "the command files (src/cli*.cpp, .hpp), which hold its flag parsers and also the commands it does not run" ;;
    agent_inbox) echo "the agent (coord/src)" ;;
  esac
}
coverage=""
for target in scene_loader cli_args agent_inbox; do
  dirs=("$work/new/$target" "tests/fuzz/corpus/$target")
  [ -d "tests/fuzz/regressions/$target" ] && dirs+=("tests/fuzz/regressions/$target")
  binary="build/fuzz-coverage/tests/fuzz/fuzz_$target"
  LLVM_PROFILE_FILE="$work/$target.profraw" "$binary" -runs=0 "${dirs[@]}" >"$work/$target.replay.log" 2>&1
  llvm-profdata-14 merge -sparse "$work/$target.profraw" -o "$work/$target.profdata"
  # The report's rows of the files under test: lines (column 8) and missed lines (column 9).
  read -r lines missed < <(llvm-cov-14 report "$binary" -instr-profile="$work/$target.profdata" |
    awk -v files="$(under_test "$target")" '$1 ~ files { l += $8; m += $9 } END { print l, m }')
  covered=$((lines - missed))
  percent="$(awk -v c="$covered" -v l="$lines" 'BEGIN { printf "%.1f %%", 100 * c / l }')"
  inputs="$(find "${dirs[@]}" -type f | wc -l)"
  coverage+="fuzz $target: line coverage $percent ($covered of $lines lines) of $(what "$target"), replaying $inputs inputs"$'\n'
done
echo "$coverage"
{
  echo "# Fuzzing (issue 20, item 2)"
  echo
  echo "\`FUZZ_PRESET=$preset bash bench/fuzz.sh $seconds\` on $(date -u +%Y-%m-%d), $(nproc) cores, clang $(clang++ -dumpversion)"
  if [ "$preset" = fuzz ]; then sanitizers="ASan+UBSan"; else sanitizers="no sanitizer (FUZZ_PRESET=$preset)"; fi
  echo "(libFuzzer, $sanitizers, one process per target, $seconds s each, committed corpus and"
  echo "regressions as the start; no crash: a crash would have stopped the script):"
  echo
  echo "$results" | sed 's/^/- /'
  echo
  echo "Line coverage (clang source-based coverage: the fuzz-coverage preset's build replays the"
  echo "committed corpus, the regressions and the inputs the run added with libFuzzer -runs=0;"
  echo "llvm-profdata-14 merge, llvm-cov-14 report on the files named):"
  echo
  printf '%s' "$coverage" | sed 's/^/- /'
} > bench/results/fuzz.md
echo "wrote bench/results/fuzz.md"
