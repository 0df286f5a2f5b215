#!/usr/bin/env python3
"""Planner settings compared (a benchmark: it reports, it never fails on a number): target
assignment (`eta_sim --method intdirtgt`) on SEEDS generated scenarios x PERIODS periods for each
configuration, summed over scenarios and periods. `--set explored` (the default): the local
MILP's explored rectangles; `--set search`: restarts of the position search.

Columns: targets covered and known, pairs connected (C) and apart (A), area explored (the
simulator's ground-truth raster: mean over the periods and at the end, as a share of the box),
the median planning time per robot and period (host; a wall-clock number, so compare on one
machine), local solves proven optimal, shrinks, and targets covered against the first row
scenario by scenario (mean difference per scenario and its standard error: runs of different
planners diverge, so a sum alone does not say whether a difference is more than noise).

usage: explore_sweep.py ETA_SIM [--set explored|search] [--seeds N] [--first-seed S] [--periods N] [--jobs J]
prints a markdown table; each configuration's eta_sim options are in its first column."""
import argparse
import concurrent.futures
import math
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from quality import run  # noqa: E402  (one runner of eta_sim for both benchmarks)

SETS = {}
SETS["explored"] = [
    ("closest (the default)", []),
    ("closest, margin 100", ["--explored-margin", "100"]),
    ("closest, margin 100, self only", ["--explored-margin", "100", "--local-explorers", "1"]),
    ("reach", ["--explored-view", "reach"]),
    ("reach, margin 100", ["--explored-view", "reach", "--explored-margin", "100"]),
    ("reach, self only", ["--explored-view", "reach", "--local-explorers", "1"]),
    ("reach, margin 50, self only", ["--explored-view", "reach", "--explored-margin", "50", "--local-explorers", "1"]),
    ("reach, margin 100, self only", ["--explored-view", "reach", "--explored-margin", "100", "--local-explorers", "1"]),
    ("reach, margin 100, self only, 3 rectangles",
     ["--explored-view", "reach", "--explored-margin", "100", "--local-explorers", "1", "--local-explored", "3"]),
]
SETS["search"] = [
    ("8 restarts at the first 2 heuristic calls of a solve (the default)", []),
    ("no restarts: one Sweep descent per call (the default before)", ["--search-restarts", "0"]),
    ("8 restarts at every heuristic call", ["--search-restart-calls", "255"]),
]


def one(sim, seed, periods, extra, tmpdir):
    out = os.path.join(tmpdir, "s%d_%d.json" % (seed, abs(hash(tuple(extra))) % 100000))
    r, _, box = run(sim, "random:%d" % seed, "intdirtgt", periods, 1, out, extra=extra)
    return r, box


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sim")
    ap.add_argument("--set", choices=sorted(SETS), default="explored")
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--periods", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    print("| %s (eta_sim options) |" % ("explored rectangles of the local MILP" if a.set == "explored" else "position search"), end="")
    print(" covered | known | connected (C) | apart (A) "
          "| explored: mean / at the end | plan time median (host) | local solves optimal | shrinks "
          "| covered against the first row: per scenario, mean +- s.e. |", sep="")
    print("|---|---|---|---|---|---|---|---|---|---|")
    first = None
    with tempfile.TemporaryDirectory() as tmpdir, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for name, extra in SETS[a.set]:
            seeds = range(a.first_seed, a.first_seed + a.seeds)
            runs = list(pool.map(lambda s: one(a.sim, s, a.periods, extra, tmpdir), seeds))
            per = [sum(r["covered"]) for r, _ in runs]
            if first is None:
                first = per
                against = "-"
            else:
                d = [y - x for x, y in zip(first, per)]
                se = statistics.stdev(d) / math.sqrt(len(d)) if len(d) > 1 else 0.0
                against = "%+.2f +- %.2f" % (statistics.mean(d), se)
            cov = sum(sum(r["covered"]) for r, _ in runs)
            known = sum(sum(r["known"]) for r, _ in runs)
            conn = sum(sum(r["connected"]) for r, _ in runs)
            apart = sum(sum(r["apart"]) for r, _ in runs)
            area = sum(sum(r["explored_area"]) for r, _ in runs) / sum(b * a.periods for _, b in runs)
            final = statistics.mean(r["explored_area"][-1] / b for r, b in runs)
            time_us = statistics.median(r["plan_time_us_median"] for r, _ in runs)
            solves = [g for r, _ in runs for g in r["solves"]]
            optimal = sum(1 for g in solves if g["status"] == "optimal")
            shrinks = sum(r["shrinks"] for r, _ in runs)
            opts = " ".join(extra) if extra else "(none)"
            print("| %s (`%s`) | %d | %d | %d | %d | %.1f%% / %.1f%% | %.2f ms | %d / %d | %d | %s |" %
                  (name, opts, cov, known, conn, apart, 100 * area, 100 * final, time_us / 1000, optimal, len(solves), shrinks,
                   against))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
