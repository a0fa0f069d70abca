#!/usr/bin/python3
"""Writes the paper's Table 3 beside one or more of our sweeps.

usage: table3_compare.py --sweep LABEL=runs.csv [--sweep LABEL=runs.csv ...] --out FILE.md
                         [--title TEXT] [--command TEXT]
Each sweep is a `cobuild sweep` runs.csv; LABEL names its columns (e.g. "kinematic robust").
"""
import argparse
import collections
import csv

# Table 3 of the paper: loss 0..100 % in steps of 10.
PAPER_LOSS = [0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100]
PAPER = {
    0: {"runs": [100, 100, 100, 100, 100, 98, 59, 4, 0, 0, 0]},
    1: {"runs": [100, 100, 100, 100, 100, 95, 48, 3, 0, 0, 0],
        "cl": [22, 22, 27, 27, 20, 19, 15, 13, 5, 4, 100]},
    2: {"runs": [83, 79, 81, 78, 77, 72, 30, 2, 0, 0, 0],
        "cl": [39, 45, 33, 42, 31, 27, 27, 18, 19, 25, 100]},
}


def cells(path):
    """(loss %, failures) -> counts of runs, completed, crashed leader, feasible, violations."""
    out = collections.OrderedDict()
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (round(float(row["loss"]) * 100), int(row["failures"]))
            c = out.setdefault(key, collections.Counter())
            c["runs"] += 1
            c["completed"] += int(row["completed"])
            c["cl"] += int(row["failed_leader"])
            c["feasible"] += int(row["feasible"])
            c["feasible_completed"] += int(row["completed"]) * int(row["feasible"])
            c["violations"] += int(row["violations"])
    return out


def value(sweep, loss, failures, field):
    cell = sweep.get((loss, failures))
    return "-" if cell is None else str(cell[field])


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sweep", action="append", required=True, metavar="LABEL=CSV")
    parser.add_argument("--out", required=True)
    parser.add_argument("--title", default="Table 3 beside the paper")
    parser.add_argument("--command", default="")
    args = parser.parse_args()
    sweeps = []
    for spec in args.sweep:
        label, sep, path = spec.partition("=")
        if not sep or not label or not path:
            parser.error(f"--sweep {spec!r}: expected LABEL=runs.csv")
        sweeps.append((label, cells(path)))
    runs_per_cell = max(c["runs"] for _, s in sweeps for c in s.values())
    labels = [label for label, _ in sweeps]

    lines = ["# " + args.title, ""]
    if args.command:
        lines += ["Made by: `" + args.command + "`", ""]
    lines += [
        f"Up to {runs_per_cell} runs per cell. Completed runs out of the cell's runs: the paper's "
        "Table 3 and ours (" + ", ".join(labels) + "). #CL: runs where a crashed robot was a "
        "coalition leader at its crash. feasible: runs whose surviving team could still do the "
        "mission (ours only; our fault picker draws from the seed alone, so a seed crashes the "
        "same robots at every loss rate and the count is the same down a column).", ""]
    for failures in (0, 1, 2):
        title = {0: "No failure", 1: "1 robot failure", 2: "2 robot failures"}[failures]
        header = "| loss (%) | paper |" + "".join(f" {l} |" for l in labels)
        rule = "|---|---|" + "---|" * len(labels)
        if failures:
            header += " #CL paper |" + "".join(f" #CL {l} |" for l in labels)
            header += "".join(f" feasible {l} |" for l in labels)
            rule += "---|" * (1 + 2 * len(labels))
        lines += [f"## {title}", "", header, rule]
        for i, loss in enumerate(PAPER_LOSS):
            row = f"| {loss} | {PAPER[failures]['runs'][i]} |"
            row += "".join(f" {value(s, loss, failures, 'completed')} |" for _, s in sweeps)
            if failures:
                row += f" {PAPER[failures]['cl'][i]} |"
                row += "".join(f" {value(s, loss, failures, 'cl')} |" for _, s in sweeps)
                row += "".join(f" {value(s, loss, failures, 'feasible')} |" for _, s in sweeps)
            lines.append(row)
        lines.append("")
    lines += ["## 2 robot failures: completed among the feasible runs", "",
              "| loss (%) |" + "".join(f" {l} |" for l in labels),
              "|---|" + "---|" * len(labels)]
    for loss in PAPER_LOSS:
        row = f"| {loss} |"
        for _, s in sweeps:
            c = s.get((loss, 2))
            row += f" {c['feasible_completed']}/{c['feasible']} |" if c else " - |"
        lines.append(row)
    lines += ["", "Invariant violations: " + ", ".join(
        f"{label} {sum(c['violations'] for c in s.values())}" for label, s in sweeps) + ".", ""]
    with open(args.out, "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
