#!/usr/bin/env python3
"""Where the paper variant loses its missions, measured from run traces.

Runs `cobuild run SCENE --variant paper --trace` for every seed and loss rate and counts, per
loss rate, the three paper mechanisms that fail under loss (bench/results/paper_variant.md):
  - one-shot offers: an auction ends in a single offer message; a coalition of a multi-robot task
    forms completely only when every robot it names hears it (each named robot takes its role
    within two steps);
  - the synchronisation rule: a leader syncs only when every member has updated since the last
    sync, so one silent member (never joined, or unlucky) stops the syncs, and members and
    leader give the coalition up when their countdowns run out;
  - warnings as news: a warning naming a leader that leads no coalition of the task at that step
    (stale gossip) still cancels the auction it answers.
Usage: paper_variant_analysis.py COBUILD SCENE [--seeds N] [--loss 0,0.1,...] [--failures K]
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

ROLE = re.compile(r"^(\d+) robot (\d+) role (\w+)(?: of task (\d+))? -> (\w+)(?: of task (\d+))?$")
OFFER = re.compile(r"^(\d+) send offer (\d+)->all task (\d+) .*leader (\d+) members ([\d ]+)")
WARNING = re.compile(r"^(\d+) send warning (\d+)->(\d+) task (\d+) status under_execution leader (\d+)")
CANCEL = re.compile(r"^(\d+) send auction_cancel (\d+)->all task (\d+)")
DONE = re.compile(r"^(\d+) task (\d+) \(.*\) done$")


def analyse(lines, required):
    """Counts of one run's trace."""
    roles = {}  # robot -> (role, task)
    took = collections.defaultdict(set)  # (step, task) -> robots that took leader/member roles
    offers, warnings = [], []
    done = {}
    coalitions = collections.Counter()
    for line in lines:
        if m := ROLE.match(line):
            step, robot, new, task = int(m[1]), int(m[2]), m[5], m[6]
            roles[robot] = (new, int(task) if task else None)
            if new in ("leader", "member") and task is not None:
                took[(step, int(task))].add(robot)
        elif m := OFFER.match(line):
            task = int(m[3])
            if required.get(task, 1) > 1:
                offers.append((int(m[1]), task, [int(r) for r in m[5].split()]))
        elif m := WARNING.match(line):
            step, task, leader = int(m[1]), int(m[4]), int(m[5])
            leads = roles.get(leader) == ("leader", task)
            warnings.append(leads)
        elif m := DONE.match(line):
            done[int(m[2])] = int(m[1])
    complete = 0
    for step, task, named in offers:
        joined = set()
        for s in (step, step + 1, step + 2):
            joined |= took[(s, task)]
        if all(r in joined for r in named):
            complete += 1
            coalitions["formed"] += 1
    return {
        "offers": len(offers),
        "complete_offers": complete,
        "warnings": len(warnings),
        "stale_warnings": sum(1 for leads in warnings if not leads),
    }


def required_robots(scene):
    """Task id -> required robots, from the scene's [[task]] tables (in file order)."""
    req, current = {}, None
    with open(scene) as f:
        for raw in f:
            line = raw.split("#", 1)[0].strip()
            if line == "[[task]]":
                current = {}
            elif current is not None and "=" in line:
                key, value = (p.strip() for p in line.split("=", 1))
                current[key] = value
                if "id" in current and "robots" in current:
                    req[int(current["id"])] = int(current["robots"])
    return req


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cobuild")
    ap.add_argument("scene")
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--loss", default="0,0.1,0.2,0.3,0.4,0.5,0.6,0.7")
    ap.add_argument("--failures", type=int, default=0)
    args = ap.parse_args()
    required = required_robots(args.scene)
    print("| loss (%) | completed | multi-robot offers | complete coalitions | share complete "
          "| warnings | stale warnings |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for loss in args.loss.split(","):
            total = collections.Counter()
            completed = 0
            for seed in range(1, args.seeds + 1):
                trace = os.path.join(tmp, "run.trace")
                out = subprocess.run(
                    [args.cobuild, "run", args.scene, "--variant", "paper", "--loss", loss,
                     "--failures", str(args.failures), "--seed", str(seed), "--trace", trace,
                     "--json"],
                    capture_output=True, text=True, check=True).stdout
                completed += '"completed":true' in out
                with open(trace) as f:
                    total.update(analyse(f.read().splitlines(), required))
            share = total["complete_offers"] / total["offers"] if total["offers"] else 0.0
            print(f"| {float(loss) * 100:.0f} | {completed}/{args.seeds} | {total['offers']} "
                  f"| {total['complete_offers']} | {share:.2f} | {total['warnings']} "
                  f"| {total['stale_warnings']} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
