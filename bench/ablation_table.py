#!/usr/bin/env python3
"""The ablation table: each robust switch off alone against the robust variant (bench/ablation.sh).

For every setting DIR/<setting>/runs.csv holds one sweep. A cell is one (loss, failures) pair;
its figure is the completed runs. A switch "carries" gains where turning it off loses more than
THRESHOLD runs in some cell, "no effect" where no cell moves by more than THRESHOLD either way,
and "costs" where turning it off wins more than THRESHOLD runs in some cell and loses in none.
"""
import argparse
import csv
import os
import statistics

THRESHOLD = 3  # runs per cell of 100: differences this small are seed noise
STEP_THRESHOLD = 2.0  # steps: a mean steps-to-complete change this small is noise too


def load(path):
    cells, steps = {}, {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (float(row["loss"]), int(row["failures"]))
            cells[key] = cells.get(key, 0) + int(row["completed"])
            if row["completed"] == "1":
                steps.setdefault(key, []).append(float(row["steps"]))
    return cells, steps


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", required=True)
    ap.add_argument("--backend", required=True)
    ap.add_argument("--command", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    # A setting still being swept (ablation.sh's <setting>.partial) is not in the table yet.
    names = sorted(n for n in os.listdir(args.dir)
                   if not n.endswith(".partial")
                   and os.path.isfile(os.path.join(args.dir, n, "runs.csv")))
    base_cells, base_steps = load(os.path.join(args.dir, "robust", "runs.csv"))
    keys = sorted(base_cells)
    losses = sorted({k[0] for k in keys})
    failures = sorted({k[1] for k in keys})
    lines = [f"# Ablation of the robust variant, {args.backend} backend", "",
             f"Made by: `{args.command}`", "",
             "Each row turns one robust switch off (counts: the paper's single try) and keeps "
             "every other switch on; `paper_equivalent` turns all of them off, which is the "
             "paper variant's protocol. Figures are completed runs out of the cell's runs; "
             "delta is against `robust` (every switch on) in the same cell, so a negative delta "
             f"is what the switch carries. Verdict: more than {THRESHOLD} runs lost in some cell "
             f"= carries; no cell moved by more than {THRESHOLD} = no effect; more than "
             f"{THRESHOLD} won and none lost = costs; steps only = completions within {THRESHOLD} "
             f"but the mean steps to complete (over cells both complete) moved by more than "
             f"{STEP_THRESHOLD:g}.", ""]
    header = "| setting | verdict | total | worst cell (delta) | best cell (delta) | mean steps delta |"
    lines += [header, "|---|---|---|---|---|---|"]
    rows = []
    for name in names:
        cells, steps = load(os.path.join(args.dir, name, "runs.csv"))
        deltas = {k: cells.get(k, 0) - base_cells[k] for k in keys}
        worst = min(keys, key=lambda k: (deltas[k], k))
        best = max(keys, key=lambda k: (deltas[k], k))
        if name == "robust":
            verdict = "baseline"
        elif deltas[worst] < -THRESHOLD:
            verdict = "carries"
        elif deltas[best] > THRESHOLD:
            verdict = "costs"
        else:
            verdict = "no effect"
        common = [k for k in keys if steps.get(k) and base_steps.get(k)]
        step_delta = (statistics.mean(statistics.mean(steps[k]) - statistics.mean(base_steps[k])
                                      for k in common) if common else 0.0)
        if verdict == "no effect" and abs(step_delta) > STEP_THRESHOLD:
            verdict = "steps only"
        cell = lambda k: f"{k[0] * 100:.0f} %/{k[1]}f ({deltas[k]:+d})"
        rows.append((name, verdict, sum(cells.values()), cell(worst), cell(best), step_delta,
                     cells))
    order = {"baseline": 0, "carries": 1, "costs": 2, "steps only": 3, "no effect": 4}
    rows.sort(key=lambda r: (order[r[1]], r[2], r[0]))
    for name, verdict, total, worst, best, step_delta, _ in rows:
        lines.append(f"| {name} | {verdict} | {total} | {worst} | {best} | {step_delta:+.1f} |")
    for f in failures:
        lines += ["", f"## Completed runs, {f} failure(s)", "",
                  "| setting | " + " | ".join(f"{l * 100:.0f} %" for l in losses) + " |",
                  "|---|" + "---|" * len(losses)]
        for name, _, _, _, _, _, cells in rows:
            lines.append(f"| {name} | " +
                         " | ".join(str(cells.get((l, f), 0)) for l in losses) + " |")
    with open(args.out, "w") as out:
        out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
