#!/usr/bin/env bash
# Start-up of the cobuild binary (issue 19, item 8): `cobuild --help` and a kinematic
# `cobuild run scenes/construction.toml` without recording, medians of REPS spawns pinned to
# CPU, and the shared libraries each binary loads (ldd). Writes bench/results/startup.md.
#   bash bench/startup.sh                      this build (build/release)
#   BASELINE=/path/to/old/cobuild bash bench/startup.sh   ... against an older binary, same run
# Environment: REPS (default 20), CPU (default 1), PRESET (default release), OUT, BASELINE_LABEL
# (what the baseline is, for the results file).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
preset="${PRESET:-release}"
reps="${REPS:-20}"
cpu="${CPU:-1}"
out="${OUT:-bench/results/startup.md}"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j 2 --target cobuild cobuild_recorder startup_bench >/dev/null
bin="build/$preset/src/cobuild"
json="$(mktemp /tmp/cobuild_startup.XXXXXX.json)"
trap 'rm -f "$json"' EXIT

libs() { ldd "$1" | grep -c '=>\|ld-linux' || true; }
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
COBUILD_BIN="$here/$bin" COBUILD_BASELINE_BIN="${BASELINE:-}" \
  taskset -c "$cpu" "build/$preset/bench/startup_bench" \
  --benchmark_repetitions="$reps" --benchmark_enable_random_interleaving=true \
  --benchmark_report_aggregates_only=true --benchmark_out="$json" --benchmark_out_format=json
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"

current_libs="$(libs "$bin")"
recorder_libs="$(libs "build/$preset/src/cobuild_recorder.so")"
baseline_libs=""
[ -n "${BASELINE:-}" ] && baseline_libs="$(libs "$BASELINE")"

python3 - "$json" "$out" "$reps" "$cpu" "$load_before" "$load_after" "$current_libs" \
  "$recorder_libs" "$baseline_libs" "${BASELINE:-}" "${BASELINE_LABEL:-${BASELINE:-}}" <<'PY'
import json, sys
(path, out, reps, cpu, load_before, load_after, current_libs, recorder_libs, baseline_libs,
 baseline, baseline_label) = sys.argv[1:]
data = json.load(open(path))
median = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name") == "median":
        median[b["run_name"].split("/iterations")[0]] = b["real_time"]
ctx = data["context"]
lines = [
    "# cobuild start-up (issue 19, item 8)",
    "",
    "Wall time from spawning the binary to its exit; median of %s spawns each, pinned to CPU %s," % (reps, cpu),
    "the benchmarks interleaved at random, stdout and stderr to /dev/null. Target: <= 25 ms median.",
    "",
    "Command: `%sbash bench/startup.sh` (bench/startup_bench.cpp)." % (("BASELINE=" + baseline + " ") if baseline else ""),
    "Machine: %d CPUs at %.0f MHz; load average %s before, %s after (other jobs were running)." % (
        ctx.get("num_cpus", 0), ctx.get("mhz_per_cpu", 0), load_before, load_after),
    "",
    "| binary | shared libraries loaded (ldd, without the vDSO) | `cobuild --help` ms | kinematic `cobuild run scenes/construction.toml` ms |",
    "|---|---:|---:|---:|",
]
rows = [("current", "this build", current_libs)]
if baseline:
    rows.append(("baseline", "baseline: %s" % baseline_label, baseline_libs))
for key, label, libs in rows:
    h = median.get("startup/%s/help" % key)
    r = median.get("startup/%s/run_kinematic" % key)
    lines.append("| %s | %s | %.1f | %.1f |" % (label, libs, h, r))
if baseline:
    for name, what in (("help", "--help"), ("run_kinematic", "run")):
        c = median["startup/current/%s" % name]
        b = median["startup/baseline/%s" % name]
        lines.append("")
        lines.append("`%s`: baseline / current = %.1fx." % (what, b / c))
lines += [
    "",
    "Recording (--video, --frames, --timeline) loads the recorder module `cobuild_recorder.so` on",
    "first use; it and what it loads come to %s shared libraries (ldd of the module)." % recorder_libs,
    "",
]
open(out, "w").write("\n".join(lines))
print("\n".join(lines))
PY
