#!/usr/bin/env python3
"""The paired comparison of eta_local_vs_cbc (--compare-*, --no-cbc): every plan() solve of a run
is solved again on its local world (planner::solve_local_world()) with a variant tuning.
- The run's own tuning as the variant reproduces every answer and the run's pivots, scorings and
  nodes exactly (the re-solve is the planner's solve, not an approximation of it).
- A variant with fewer restarts spends fewer scorings (the variant's tuning is the one solved).
On a clustered generated scenario and the paper run, new ground and the default objective.

usage: check_paired.py ETA_LOCAL_VS_CBC"""
import re
import subprocess
import sys

PAIRED = re.compile(r"on (\d+) plan\(\) solves \((\d+) without an answer from either\): better (\d+), worse (\d+), same (\d+)")
WORK = re.compile(r"pivots (\d+) against (\d+) \(x[0-9.]+\), scorings (\d+) against (\d+) \(x[0-9.]+\), nodes (\d+) against (\d+)")


def run(tool, scenario, preset, variant):
    cmd = [tool, "--scenario", scenario, "--preset", preset, "--steps", "3", "--no-cbc", "--search-restarts", "6",
           "--compare-restarts", str(variant)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    p, w = PAIRED.search(r.stdout), WORK.search(r.stdout)
    if r.returncode != 0 or not p or not w:
        print("FAIL: %s: exit %d\n%s%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr[-300:]))
        sys.exit(1)
    return [int(v) for v in p.groups()], [int(v) for v in w.groups()]


def main():
    tool = sys.argv[1]
    failures = []
    for scenario in ("random:101:layout=clustered", "paper"):
        for preset in ("new-ground", "default"):
            (n, unsolved, better, worse, same), (vp, p, vs, s, vn, nn) = run(tool, scenario, preset, 6)
            where = "%s %s" % (scenario, preset)
            print("%s, same tuning: %d solves, better %d worse %d same %d; pivots %d/%d scorings %d/%d nodes %d/%d"
                  % (where, n, better, worse, same, vp, p, vs, s, vn, nn))
            if n == 0 or unsolved != 0 or better != 0 or worse != 0 or same != n or vp != p or vs != s or vn != nn:
                failures.append("%s: the run's own tuning did not reproduce the run" % where)
            _, (_, _, fewer, s0, _, _) = run(tool, scenario, preset, 0)
            print("%s, no restarts: scorings %d against %d" % (where, fewer, s0))
            if not fewer < s0:
                failures.append("%s: a variant without restarts spent %d scorings, the run %d" % (where, fewer, s0))
    for f in failures:
        print("FAIL: " + f)
    print("PASS" if not failures else "FAIL")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
