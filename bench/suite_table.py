#!/usr/bin/env python3
"""The scene suite's results table from its sweeps' runs.csv files (see bench/suite.sh).

  suite_table.py --sweep SCENE=BACKEND=runs.csv ... --command TEXT --out FILE.md

Per scene and cell (loss x failures): completed / feasible runs on each backend, and whether
box2d meets issue 18's targets there: at least 95 % of feasible runs at 0 and 30 % loss, 85 % at
60 %, and never more than 5 points below kinematic. Safety violations are counted per backend;
`liveness` violations (a loss-free, crash-free run that did not complete) are left out of the
safety count since the completion columns already show them.
"""
import argparse
import csv
import collections

TARGET = {0.0: 95.0, 0.3: 95.0, 0.6: 85.0}
MAX_BELOW_KINEMATIC = 5.0  # points


def read(path):
    cells = collections.defaultdict(lambda: [0, 0, 0])  # (loss, failures) -> completed, feasible, runs
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (round(float(row["loss"]), 6), int(row["failures"]))
            cell = cells[key]
            cell[2] += 1
            feasible = row["feasible"] == "1"
            cell[1] += feasible
            cell[0] += feasible and row["completed"] == "1"
    return cells


def violation_counts(runs_csv):
    """Safety violations by invariant from the sweep's violations.csv beside runs.csv."""
    counts = collections.Counter()
    path = runs_csv.rsplit("/", 1)[0] + "/violations.csv"
    try:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                counts[row["invariant"]] += 1
    except FileNotFoundError:
        pass
    counts.pop("liveness", None)
    return counts


def pct(c, f):
    return 100.0 * c / f if f else 100.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sweep", action="append", required=True, help="SCENE=BACKEND=runs.csv")
    ap.add_argument("--command", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    data = collections.OrderedDict()
    for s in a.sweep:
        scene, backend, path = s.split("=", 2)
        data.setdefault(scene, {})[backend] = (read(path), violation_counts(path))
    header = ["# The scene suite on both backends", "",
             f"Command: `{a.command}`", "",
             "Each cell: completed / feasible runs (a run is feasible when its surviving team can "
             "still do the mission). `target`: box2d at least 95 % of feasible runs at 0 and 30 % "
             "loss, 85 % at 60 %, and no more than 5 points below kinematic (issue 18). The "
             "kinematic backend has no obstacles or contacts: it is the coordination's reference.",
             ""]
    lines = []
    summary = []
    for scene, backends in data.items():
        kin, kin_viol = backends.get("kinematic", ({}, collections.Counter()))
        box, box_viol = backends.get("box2d", ({}, collections.Counter()))
        lines += [f"## {scene}", "", "| loss (%) | failures | kinematic | box2d | target |",
                  "|---|---|---|---|---|"]
        met = 0
        cells = sorted(set(kin) | set(box))
        for key in cells:
            k = kin.get(key, [0, 0, 0])
            b = box.get(key, [0, 0, 0])
            want = TARGET.get(key[0])
            ok = "-"
            if want is not None and key in box:
                bp, kp = pct(b[0], b[1]), pct(k[0], k[1])
                good = bp >= want and (key not in kin or bp >= kp - MAX_BELOW_KINEMATIC)
                ok = "met" if good else "**not met**"
                met += good
            lines.append(f"| {key[0] * 100:g} | {key[1]} | {k[0]} / {k[1]} | {b[0]} / {b[1]} | {ok} |")
        def viol_text(c):
            return f"{sum(c.values())}" + (
                " (" + ", ".join(f"{n} {v}" for n, v in sorted(c.items())) + ")" if c else "")
        lines += ["", f"Safety violations: kinematic {viol_text(kin_viol)}, box2d {viol_text(box_viol)}.", ""]
        summary.append(f"| {scene} | {met} / {len(cells)} | {sum(box_viol.values())} |")
    lines = header + ["## Summary", "",
                      "| scene | box2d cells meeting the target | box2d safety violations |",
                      "|---|---|---|"] + summary + [""] + lines
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
