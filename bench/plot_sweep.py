#!/usr/bin/python3
"""Plots of `cobuild sweep` runs.csv files, for any grid: completion (Table 3 as a figure) and
Figs. 8-10 of the paper (steps to complete, total active execution time, messages).

usage: /usr/bin/python3 bench/plot_sweep.py RUNS.csv [RUNS.csv ...] --out DIR [--x COLUMN]
writes DIR/completion, DIR/fig8_steps, DIR/fig9_active_time and DIR/fig10_messages, each as .png
and .svg (`cobuild report DIR` runs this on DIR/runs.csv into DIR/plots).

One panel per failure count; one line per series: the CSV (when several are given), backend,
protocol variant and every swept column (the --grid columns, between `variant` and `loss`) that
is not on the x axis. The x axis is --x, else the loss rate (%) when it takes several values,
else the first swept column that does. Completion: the share of completed runs with its 95 %
Wilson score interval. Figs. 8-10: the mean over all runs of a cell (a run that does not
complete counts the steps it ran) with the 95 % interval of the mean (normal approximation,
mean +- 1.96 s / sqrt(n)).

Run it with the system interpreter (/usr/bin/python3, whose python3-matplotlib run.sh installs):
a `python3` on PATH from pyenv or a virtualenv may not have matplotlib.
"""
import argparse
import collections
import csv
import math
import os
import sys

try:
    import matplotlib
except ImportError:
    sys.exit(f"plot_sweep.py: error: {sys.executable} has no matplotlib; run it with "
             "/usr/bin/python3 (bash run.sh setup installs python3-matplotlib)")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

Z95 = 1.959963984540054
FIGURES = [
    ("steps", "fig8_steps", "Steps to complete the mission (Fig. 8)", "steps"),
    ("active_time", "fig9_active_time", "Total active execution time (Fig. 9)", "robot-steps"),
    ("messages", "fig10_messages", "Messages sent (Fig. 10)", "messages"),
]
METRIC_COLUMNS = {"completed", "steps", "active_time", "messages", "receptions", "delivered",
                  "lost", "distance", "feasible", "failed_leader", "crashed", "violations",
                  "trace_hash", "fail_step", "max_steps", "seed", "scene", "scene_hash"}


def wilson(successes, n):
    """95 % Wilson score interval of a proportion: (low, high)."""
    if n == 0:
        return float("nan"), float("nan")
    p = successes / n
    denominator = 1 + Z95 ** 2 / n
    center = (p + Z95 ** 2 / (2 * n)) / denominator
    half = Z95 * math.sqrt(p * (1 - p) / n + Z95 ** 2 / (4 * n * n)) / denominator
    return max(0.0, center - half), min(1.0, center + half)


def mean_interval(values):
    """Mean and the half-width of its 95 % interval (normal approximation)."""
    n = len(values)
    if n == 0:
        return float("nan"), float("nan")
    mean = sum(values) / n
    if n == 1:
        return mean, 0.0
    variance = sum((v - mean) ** 2 for v in values) / (n - 1)
    return mean, Z95 * math.sqrt(variance / n)


def swept_columns(header):
    """The --grid columns: between `variant` and `loss` (none in older CSVs)."""
    if "variant" in header and "loss" in header:
        return header[header.index("variant") + 1:header.index("loss")]
    return []


def load(paths):
    """rows (dicts with a `_file` key) and the dimension columns in order."""
    rows, dimensions = [], []
    for path in paths:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            for column in ["backend", "variant"] + swept_columns(header) + ["loss", "failures"]:
                if column in header and column not in dimensions:
                    dimensions.append(column)
            for row in reader:
                row["_file"] = os.path.basename(os.path.dirname(os.path.abspath(path)))
                rows.append(row)
    if len(paths) > 1:
        dimensions.insert(0, "_file")
    return rows, dimensions


def numeric(values):
    try:
        [float(v) for v in values]
        return True
    except ValueError:
        return False


def distinct(rows, column):
    values = []
    for row in rows:
        if row.get(column, "") not in values:
            values.append(row.get(column, ""))
    if numeric(values):
        values.sort(key=float)
    return values


def choose_x(rows, dimensions, wanted):
    if wanted:
        if wanted not in dimensions:
            sys.exit(f"plot_sweep.py: error: --x {wanted}: expected one of "
                     f"{', '.join(d for d in dimensions if d != '_file')}")
        return wanted
    if len(distinct(rows, "loss")) > 1:
        return "loss"
    for column in dimensions:
        if column not in ("_file", "backend", "variant", "loss", "failures") and \
                len(distinct(rows, column)) > 1:
            return column
    return "loss"


def x_positions(values, column):
    """Numeric x (loss in %), or category positions with their labels."""
    if numeric(values):
        scale = 100.0 if column == "loss" else 1.0
        return [float(v) * scale for v in values], None
    return list(range(len(values))), values


def series_label(key, columns):
    parts = []
    for column, value in zip(columns, key):
        if column in ("_file", "backend", "variant"):
            parts.append(value)
        else:
            parts.append(f"{column}={value}" if column != "loss" else f"loss {value}")
    return " / ".join(parts) if parts else "all runs"


def figure(rows, dimensions, x_column, title, ylabel, cell_stat, name, out_dir):
    """One panel per failure count, a line per series: (y, low, high) from cell_stat(rows)."""
    failures = distinct(rows, "failures")
    series_columns = [d for d in dimensions if d not in (x_column, "failures")
                      and (d in ("_file", "backend", "variant") or len(distinct(rows, d)) > 1)]
    xs = distinct(rows, x_column)
    positions, labels = x_positions(xs, x_column)
    cells = collections.defaultdict(list)
    for row in rows:
        key = tuple(row.get(c, "") for c in series_columns)
        cells[(row["failures"], key, row[x_column])].append(row)
    keys = []
    for row in rows:
        key = tuple(row.get(c, "") for c in series_columns)
        if key not in keys:
            keys.append(key)
    fig, axes = plt.subplots(1, len(failures), figsize=(5.5 * len(failures), 4.5), squeeze=False,
                             sharey=True)
    for ax, f in zip(axes[0], failures):
        for key in keys:
            points = [(p, cell_stat(cells[(f, key, x)])) for p, x in zip(positions, xs)
                      if cells.get((f, key, x))]
            if not points:
                continue
            px = [p for p, _ in points]
            y = [s[0] for _, s in points]
            low = [max(0.0, s[0] - s[1]) for _, s in points]
            high = [max(0.0, s[2] - s[0]) for _, s in points]
            ax.errorbar(px, y, yerr=[low, high], marker="o", capsize=3,
                        label=series_label(key, series_columns))
        ax.set_title(f"{f} failure(s)" if f != "0" else "no failure")
        ax.set_xlabel("message loss rate (%)" if x_column == "loss" else x_column)
        if labels:
            ax.set_xticks(positions)
            ax.set_xticklabels(labels)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    axes[0][0].set_ylabel(ylabel)
    fig.suptitle(title)
    fig.tight_layout()
    for extension in ("png", "svg"):
        fig.savefig(os.path.join(out_dir, f"{name}.{extension}"), dpi=100)
    plt.close(fig)


def completion_stat(cell):
    done = sum(int(r["completed"]) for r in cell)
    low, high = wilson(done, len(cell))
    return 100.0 * done / len(cell), 100.0 * low, 100.0 * high


def metric_stat(column):
    def stat(cell):
        mean, half = mean_interval([float(r[column]) for r in cell])
        return mean, mean - half, mean + half
    return stat


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", nargs="+")
    parser.add_argument("--out", required=True)
    parser.add_argument("--x", default="", help="the x axis column (default: loss, or the first "
                        "swept column with several values)")
    args = parser.parse_args()
    rows, dimensions = load(args.csv)
    if not rows:
        sys.exit("plot_sweep.py: error: no runs in " + ", ".join(args.csv))
    x_column = choose_x(rows, dimensions, args.x)
    os.makedirs(args.out, exist_ok=True)
    figure(rows, dimensions, x_column, "Missions completed (Table 3), 95 % Wilson intervals",
           "completed runs (%)", completion_stat, "completion", args.out)
    for column, name, title, unit in FIGURES:
        figure(rows, dimensions, x_column, title, f"{unit} (mean, 95 % interval)",
               metric_stat(column), name, args.out)


if __name__ == "__main__":
    main()
