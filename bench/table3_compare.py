#!/usr/bin/python3
"""Writes the paper's Table 3 beside ours (kinematic backend, both protocol variants).

usage: table3_compare.py --robust runs.csv --paper runs.csv --out table3_kinematic.md [--command TEXT]
"""
import argparse
import csv
import collections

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


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--robust", required=True)
    parser.add_argument("--paper", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--command", default="")
    args = parser.parse_args()
    ours = {"robust": cells(args.robust), "paper": cells(args.paper)}
    runs_per_cell = max(c["runs"] for c in ours["robust"].values())
    lines = ["# Table 3 on the kinematic backend, beside the paper", ""]
    if args.command:
        lines += ["Made by: `" + args.command + "`", ""]
    lines += [
        f"{runs_per_cell} runs per cell. Columns per failure count: completed runs "
        "(paper | ours robust | ours paper-variant), #CL = runs where a crashed robot was a "
        "coalition leader at its crash (same order), and for ours the runs whose surviving team "
        "could still do the mission (feasible).", ""]
    header = "| loss (%) | no failure: paper | robust | paper-variant |"
    rule = "|---|---|---|---|"
    for f in (1, 2):
        header += (f" {f} failure: paper | robust | paper-variant | #CL paper | #CL robust |"
                   " #CL paper-variant | feasible robust | feasible paper-variant |")
        rule += "---|" * 8
    lines += [header, rule]
    violations = 0
    for i, loss in enumerate(PAPER_LOSS):
        row = f"| {loss} | {PAPER[0]['runs'][i]}"
        for variant in ("robust", "paper"):
            row += f" | {ours[variant].get((loss, 0), {}).get('completed', '-')}"
        for f in (1, 2):
            row += f" | {PAPER[f]['runs'][i]}"
            for variant in ("robust", "paper"):
                row += f" | {ours[variant].get((loss, f), {}).get('completed', '-')}"
            row += f" | {PAPER[f]['cl'][i]}"
            for variant in ("robust", "paper"):
                row += f" | {ours[variant].get((loss, f), {}).get('cl', '-')}"
            for variant in ("robust", "paper"):
                row += f" | {ours[variant].get((loss, f), {}).get('feasible', '-')}"
        lines.append(row + " |")
    for variant in ("robust", "paper"):
        violations += sum(c["violations"] for c in ours[variant].values())
    lines += ["", f"Invariant violations over all runs of both sweeps: {violations}.", ""]
    lines += ["With 2 failures, completed runs among the feasible ones:", "",
              "| loss (%) | robust | paper-variant |", "|---|---|---|"]
    for loss in PAPER_LOSS:
        row = f"| {loss}"
        for variant in ("robust", "paper"):
            c = ours[variant].get((loss, 2))
            row += f" | {c['feasible_completed']}/{c['feasible']}" if c else " | -"
        lines.append(row + " |")
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
