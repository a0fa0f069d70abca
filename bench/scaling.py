#!/usr/bin/python3
"""Tables and plot of the scaling series (bench/scaling.sh): time per step by part against team
size, on both backends, with each part's growth exponent (the slope of the least-squares line
through log time against log team size: time ~ robots^exponent).

usage: /usr/bin/python3 bench/scaling.py RESULTS.json [RESULTS.json ...] --command CMD
           --commit REV --range R --out PREFIX [--timeouts FILE]
reads scaling_bench's JSON outputs (every repetition's row) and writes PREFIX.md and PREFIX.png;
FILE lists the runs scaling.sh stopped (lines: backend robots reps steps timeout_s).
Run it with the system interpreter (/usr/bin/python3, whose python3-matplotlib run.sh installs).
"""
import argparse
import json
import math
import statistics
import sys

try:
    import matplotlib
except ImportError:
    sys.exit(f"scaling.py: error: {sys.executable} has no matplotlib; run it with "
             "/usr/bin/python3 (bash run.sh setup installs python3-matplotlib)")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

BACKENDS = ["kinematic", "box2d"]
PARTS = [("medium", "medium (radio delivery)"), ("agents", "agents (coord decide)"),
         ("sensing", "sensing"), ("behaviours", "behaviours (controllers)"),
         ("physics", "physics (world step)"), ("other", "other"), ("step", "whole step")]


def load(paths):
    """{(backend, robots): {"steps": [...], part: [ms per step, one per repetition]}}"""
    rows = {}
    for path in paths:
        try:
            with open(path, encoding="utf-8") as f:
                data = json.load(f)
        except (OSError, ValueError) as error:
            sys.exit(f"scaling.py: error: {path}: {error}")
        for bench in data.get("benchmarks", []):
            if bench.get("run_type") != "iteration" or not bench["name"].startswith("Scaling/"):
                continue
            backend = bench["name"].split("/")[1]
            cell = rows.setdefault((backend, int(bench["robots"])), {"steps": [], "rtf": []})
            cell["steps"].append(int(bench["steps"]))
            cell["rtf"].append(bench["realtime_factor"])
            for part, _ in PARTS:
                cell.setdefault(part, []).append(bench[f"{part}_ms"])
    if not rows:
        sys.exit("scaling.py: error: no Scaling/ rows in " + ", ".join(paths))
    return rows


def exponent(sizes, times):
    """Least-squares slope of log(time) against log(size); None with fewer than 2 usable points."""
    points = [(math.log(n), math.log(t)) for n, t in zip(sizes, times) if t > 0.0]
    if len(points) < 2:
        return None
    mx = statistics.fmean(x for x, _ in points)
    my = statistics.fmean(y for _, y in points)
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx > 0.0 else None


def ms(value):
    if value >= 100.0:
        return f"{value:,.0f}".replace(",", " ")
    if value >= 1.0:
        return f"{value:.2f}"
    return f"{value:.3f}"


def medians(rows):
    out = {}
    for key, cell in rows.items():
        out[key] = {part: statistics.median(cell[part]) for part, _ in PARTS}
        out[key]["steps"] = statistics.median(cell["steps"])
        out[key]["reps"] = len(cell["steps"])
        out[key]["rtf"] = statistics.median(cell["rtf"])
    return out


def write_markdown(med, args, out):
    lines = [
        "# Scaling: time per step by part, per team size (issue 21, item 4)",
        "",
        f"Made by `{args.command}` at commit {args.commit} (`bench/scaling.sh`: scenes from "
        "`cobuild generate --robots N --blocks N/10,N/5,N/10 --sites N/25+1 "
        f"--range {args.range}`, run by `bench/scaling_bench`, tables and plot by "
        "`bench/scaling.py`).",
        "",
        f"The radio is the range-limited one (`radio.range_limited`, {args.range} m), so the "
        "medium's cost follows the neighbours in range. One mission per repetition (seed 1, no "
        "loss, no failures, no invariant checks), at most the steps shown from the start of the "
        "mission; times per step exclude the backend's setup. Parts (`physics::StepProfile`): "
        "medium = `Medium::deliver` and `send`; agents = `coord::agent_step`; sensing = body "
        "reports (`sense`) and, on box2d, the sonar ring and camera fired after each step's "
        "physics; behaviours = starting tasks and, on box2d, the controllers and wheel forces of "
        "every sub-step; physics = Box2D's world steps (kinematic: its motion model, where "
        "controller and motion are one); other = the rest of the step (faults, trace hashing, "
        "snapshots, push progress).",
        "",
        "Machine: 2 cores, noisy (shared with other agents' builds and a niced sweep); medians "
        "of the repetitions.",
        "",
    ]
    header = "| robots | steps x reps | " + " | ".join(label for _, label in PARTS) + \
        " | real-time factor |"
    rule = "|---:|---:|" + "---:|" * len(PARTS) + "---:|"
    for backend in BACKENDS:
        sizes = sorted(n for b, n in med if b == backend)
        if not sizes:
            continue
        lines += [f"## {backend}: ms per step", "", header, rule]
        for n in sizes:
            m = med[(backend, n)]
            cells = " | ".join(ms(m[part]) for part, _ in PARTS)
            lines.append(f"| {n} | {m['steps']:.0f} x {m['reps']} | {cells} | "
                         f"{m['rtf']:.1f}x |")
        for t in args.stopped:
            if t[0] == backend:
                lines.append(f"| {t[1]} | {t[3]} x {t[2]} | not measured: stopped after {t[4]} s "
                             "(setup and steps) | | | | | | | |")
        lines.append("")
    lines += ["## Growth exponents (time per step ~ robots^k, least squares of log time on "
              "log robots over the sizes above)", "",
              "| part | " + " | ".join(BACKENDS) + " |", "|---|" + "---:|" * len(BACKENDS)]
    for part, label in PARTS:
        cells = []
        for backend in BACKENDS:
            sizes = sorted(n for b, n in med if b == backend)
            k = exponent(sizes, [med[(backend, n)][part] for n in sizes])
            cells.append("" if k is None else f"{k:.2f}")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines.append("")
    with open(out + ".md", "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


def plot(med, out):
    fig, axes = plt.subplots(1, len(BACKENDS), figsize=(12, 5), sharey=True)
    for ax, backend in zip(axes, BACKENDS):
        sizes = sorted(n for b, n in med if b == backend)
        for part, label in PARTS:
            times = [med[(backend, n)][part] for n in sizes]
            shown = [(n, t) for n, t in zip(sizes, times) if t > 0.0]
            if not shown:
                continue
            k = exponent(sizes, times)
            style = {"color": "black", "linewidth": 2.5} if part == "step" else {}
            ax.loglog([n for n, _ in shown], [t for _, t in shown], marker="o",
                      label=f"{label} (k = {k:.2f})" if k is not None else label, **style)
        ax.set_title(f"{backend} (range-limited radio)")
        ax.set_xlabel("robots")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("ms per step (median)")
    fig.suptitle("Time per step by part against team size")
    fig.tight_layout()
    fig.savefig(out + ".png", dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="+")
    parser.add_argument("--command", required=True)
    parser.add_argument("--commit", required=True)
    parser.add_argument("--range", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--timeouts")
    args = parser.parse_args()
    args.stopped = []
    if args.timeouts:
        with open(args.timeouts, encoding="utf-8") as f:
            args.stopped = [line.split() for line in f if line.strip()]
    med = medians(load(args.results))
    write_markdown(med, args, args.out)
    plot(med, args.out)
    print(f"wrote {args.out}.md and {args.out}.png")


if __name__ == "__main__":
    main()
