#!/usr/bin/env python3
"""Paired comparisons of the new-ground planner's tuning against variants (`make tuning-pairs`; a
benchmark: it reports, it never fails on a number).

usage: tuning_pairs.py ETA_LOCAL_VS_CBC OUT_DIR [--periods N]

For each variant below, `eta_local_vs_cbc --preset new-ground --no-cbc --compare-...` on two sets
of generated scenarios, each seed with a clustered and a spread start: random:201..210 (the set
the variants were chosen on) and random:301..310 (never used to choose them). Every plan() solve of
the run is solved again with the variant's tuning on the same local world, so the two answers
are of the same MILP (docs/simulator.md, "Paired comparisons of two tunings"). Per variant and
set: the solves where the variant's answer is better / worse / the same as the planner's, and
the variant's pivots and scorings as a multiple of the planner's. Writes OUT_DIR/tuning_pairs.json
and OUT_DIR/tuning_pairs.md (tables() of the JSON: docs/simulator.md shows it through
scripts/results.py).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

SETS = [("chosen on", range(201, 211)), ("never used to choose", range(301, 311))]
LAYOUTS = ("clustered", "spread")
# (name, eta_local_vs_cbc options): cheaper tunings, then their settings one at a time.
VARIANTS = [
    ("5 nodes, 16 restarts, stall 100",
     ["--compare-nodes", "5", "--compare-restarts", "16", "--compare-stall", "100"]),
    ("5 nodes, the search at each, 16 restarts, stall 100",
     ["--compare-nodes", "5", "--compare-heuristic-period", "1", "--compare-restarts", "16", "--compare-stall", "100"]),
    ("16 restarts, stall 100", ["--compare-restarts", "16", "--compare-stall", "100"]),
    ("stall 100", ["--compare-stall", "100"]),
    ("5 nodes", ["--compare-nodes", "5"]),
    ("10 nodes", ["--compare-nodes", "10"]),
]
PAIRED = re.compile(r"variant against the run on (\d+) plan\(\) solves \((\d+) without an answer from either\): "
                    r"better (\d+), worse (\d+), same (\d+)")
WORK = re.compile(r"variant work on those: pivots (\d+) against (\d+) \(x[0-9.]+\), scorings (\d+) against (\d+) "
                  r"\(x[0-9.]+\), nodes (\d+) against (\d+)")


def pair(tool, scenario, periods, options):
    """One scenario's pairing: (paired, better, worse, same, pivots, run pivots, scorings, run scorings)."""
    cmd = [tool, "--scenario", scenario, "--preset", "new-ground", "--steps", str(periods), "--no-cbc"] + options
    r = subprocess.run(cmd, capture_output=True, text=True)
    p, w = PAIRED.search(r.stdout), WORK.search(r.stdout)
    if r.returncode not in (0, 1) or p is None or w is None:
        sys.exit("tuning_pairs: %s failed (%d): %s" % (" ".join(cmd), r.returncode, (r.stdout + r.stderr)[-600:]))
    paired, _, better, worse, same = (int(v) for v in p.groups())
    vp, rp, vs, rs, _, _ = (int(v) for v in w.groups())
    return paired, better, worse, same, vp, rp, vs, rs


def tables(result):
    """The markdown table of a tuning_pairs.json."""
    lines = ["| variant (against `new_ground_settings()`) | scenarios | local MILPs | variant better / worse / same | "
             "variant's pivots | variant's scorings |", "|---|---|---|---|---|---|"]
    for v in result["variants"]:
        for s in v["sets"]:
            lines.append("| %s | %s (%s) | %d | %d / %d / %d | x%.2f | x%.2f |" % (
                v["name"], s["name"], s["scenarios"], s["paired"], s["better"], s["worse"], s["same"],
                s["pivots"] / max(1, s["run_pivots"]), s["scorings"] / max(1, s["run_scorings"])))
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tool")
    ap.add_argument("out")
    ap.add_argument("--periods", type=int, default=10)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    t0 = time.monotonic()
    result = {"periods": a.periods, "variants": []}
    for name, options in VARIANTS:
        entry = {"name": name, "options": options, "sets": []}
        for set_name, seeds in SETS:
            tot = dict(name=set_name, scenarios="random:%d..%d, clustered and spread" % (seeds[0], seeds[-1]), paired=0,
                       better=0, worse=0, same=0, pivots=0, run_pivots=0, scorings=0, run_scorings=0)
            for seed in seeds:
                for layout in LAYOUTS:
                    r = pair(a.tool, "random:%d:layout=%s" % (seed, layout), a.periods, options)
                    for k, v in zip(("paired", "better", "worse", "same", "pivots", "run_pivots", "scorings", "run_scorings"), r):
                        tot[k] += v
            entry["sets"].append(tot)
        result["variants"].append(entry)
        print("tuning_pairs: %s done (%.0f s)" % (name, time.monotonic() - t0), file=sys.stderr)
    result["seconds"] = round(time.monotonic() - t0, 1)
    with open(os.path.join(a.out, "tuning_pairs.json"), "w") as fh:
        json.dump(result, fh, indent=1)
    with open(os.path.join(a.out, "tuning_pairs.md"), "w") as fh:
        fh.write("\n".join(tables(result)) + "\n")
    print("\n".join(tables(result)))


if __name__ == "__main__":
    main()
