#!/usr/bin/python3
"""Writes the paper's Table 3 beside one or more of our sweeps.

usage: table3_compare.py --sweep LABEL=runs.csv [--sweep LABEL=runs.csv ...] --out FILE.md
                         [--title TEXT] [--command TEXT]
Each sweep is a `cobuild sweep` runs.csv; LABEL names its columns (e.g. "kinematic robust").
Any grid: the rows are the paper's loss rates and the sweeps' own, the sections the paper's
failure counts and the sweeps' own; a cell neither has is "-". A runs.csv holding several
groups (backend, variant, --grid values) gives a column per group, "LABEL group".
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


def loss_key(text):
    """A loss rate in %, as the table shows it: 30, 12.5."""
    percent = round(float(text) * 100, 6)
    return int(percent) if percent == int(percent) else percent


def cells(path):
    """group -> (loss %, failures) -> counts of runs, completed, crashed leader, feasible,
    violations; a group is the backend, variant and --grid values of the rows (one group for
    a plain sweep)."""
    groups = collections.OrderedDict()
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        swept = header[header.index("variant") + 1:header.index("loss")] \
            if "variant" in header and "loss" in header else []
        for row in reader:
            group = (row.get("backend", ""), row.get("variant", "")) + tuple(
                f"{c}={row[c]}" for c in swept)
            out = groups.setdefault(group, collections.OrderedDict())
            key = (loss_key(row["loss"]), int(row["failures"]))
            c = out.setdefault(key, collections.Counter())
            c["runs"] += 1
            c["completed"] += int(row["completed"])
            c["cl"] += int(row["failed_leader"])
            c["feasible"] += int(row["feasible"])
            c["feasible_completed"] += int(row["completed"]) * int(row["feasible"])
            c["violations"] += int(row["violations"])
    return groups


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
        groups = cells(path)
        for group, counts in groups.items():
            sweeps.append((label if len(groups) == 1 else f"{label} {' '.join(group)}", counts))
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
    losses = sorted(set(PAPER_LOSS) | {loss for _, s in sweeps for loss, _ in s})
    failure_counts = sorted(set(PAPER) | {f for _, s in sweeps for _, f in s})

    def paper(failures, loss, field):
        if failures not in PAPER or loss not in PAPER_LOSS or field not in PAPER[failures]:
            return "-"
        return PAPER[failures][field][PAPER_LOSS.index(loss)]

    for failures in failure_counts:
        title = "No failure" if failures == 0 else (
            "1 robot failure" if failures == 1 else f"{failures} robot failures")
        header = "| loss (%) | paper |" + "".join(f" {l} |" for l in labels)
        rule = "|---|---|" + "---|" * len(labels)
        if failures:
            header += " #CL paper |" + "".join(f" #CL {l} |" for l in labels)
            header += "".join(f" feasible {l} |" for l in labels)
            rule += "---|" * (1 + 2 * len(labels))
        lines += [f"## {title}", "", header, rule]
        for loss in losses:
            row = f"| {loss} | {paper(failures, loss, 'runs')} |"
            row += "".join(f" {value(s, loss, failures, 'completed')} |" for _, s in sweeps)
            if failures:
                row += f" {paper(failures, loss, 'cl')} |"
                row += "".join(f" {value(s, loss, failures, 'cl')} |" for _, s in sweeps)
                row += "".join(f" {value(s, loss, failures, 'feasible')} |" for _, s in sweeps)
            lines.append(row)
        lines.append("")
    lines += ["## 2 robot failures: completed among the feasible runs", "",
              "| loss (%) |" + "".join(f" {l} |" for l in labels),
              "|---|" + "---|" * len(labels)]
    for loss in losses:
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
