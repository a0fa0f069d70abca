#!/usr/bin/python3
"""Figs. 8-10 of the paper from sweep runs.csv files: steps to complete, total active execution
time and messages against the loss rate, mean +- standard deviation per failure count, one panel
per CSV (protocol variant / backend).

usage: /usr/bin/python3 bench/plot_sweep.py RUNS.csv [RUNS.csv ...] --out DIR
writes DIR/fig8_steps.png, DIR/fig9_active_time.png, DIR/fig10_messages.png
"""
import argparse
import collections
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIGURES = [
    ("steps", "fig8_steps.png", "Steps to complete the mission (Fig. 8)", "steps"),
    ("active_time", "fig9_active_time.png", "Total active execution time (Fig. 9)",
     "robot-steps"),
    ("messages", "fig10_messages.png", "Messages sent (Fig. 10)", "messages"),
]


def load(path):
    """label, {failures: {loss: [rows]}}"""
    data = collections.defaultdict(lambda: collections.defaultdict(list))
    label = os.path.basename(os.path.dirname(os.path.abspath(path)))
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            label = f"{row['backend']} / {row['variant']}"
            data[int(row["failures"])][float(row["loss"])].append(row)
    return label, data


def mean_std(values):
    if not values:
        return float("nan"), float("nan")
    mean = sum(values) / len(values)
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / len(values))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("csv", nargs="+")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    sets = [load(path) for path in args.csv]
    os.makedirs(args.out, exist_ok=True)
    for column, name, title, unit in FIGURES:
        fig, axes = plt.subplots(1, len(sets), figsize=(6 * len(sets), 4.5), squeeze=False,
                                 sharey=True)
        for ax, (label, data) in zip(axes[0], sets):
            for failures in sorted(data):
                losses = sorted(data[failures])
                stats = [mean_std([float(r[column]) for r in data[failures][l]]) for l in losses]
                ax.errorbar([100 * l for l in losses], [s[0] for s in stats],
                            yerr=[s[1] for s in stats], marker="o", capsize=3,
                            label=f"{failures} failure(s)" if failures else "no failure")
            ax.set_title(label)
            ax.set_xlabel("message loss rate (%)")
            ax.grid(True, alpha=0.3)
            ax.legend()
        axes[0][0].set_ylabel(f"{unit} (mean ± std over all runs)")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, name), dpi=100)
        plt.close(fig)


if __name__ == "__main__":
    main()
