#!/usr/bin/env python3
"""Exchange rounds converge within a period: on generated scenarios (eta_sim --scenario random:SEED,
target assignment, 20 periods, 5 rounds), the team objective of the plans (exact evaluator, whole
team: the JSON's round_objective after plan() and after each round), summed over every period of
every scenario, does not fall from one round to the next. A robot that went back to a plan it gave
up earlier in the period (a neighbour's directive from plan() time) made round 5 worse than round 4
before; the planner no longer takes an abandoned plan again.

usage: check_rounds.py ETA_SIM [SEEDS]"""
import json
import os
import subprocess
import sys
import tempfile


def main():
    sim = sys.argv[1]
    seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 40
    rounds = 5
    sums = [0] * (rounds + 1)
    periods = 0
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run.json")
        for seed in range(1, seeds + 1):
            cmd = [sim, "--scenario", "random:%d" % seed, "--method", "intdirtgt", "--steps", "20", "--rounds", str(rounds),
                   "--json", out, "--quiet"]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                print("FAIL: %s: exit %d %s" % (" ".join(cmd), r.returncode, r.stderr[-300:]))
                return 1
            m = json.load(open(out))["methods"][0]
            for x in m["round_objective"]:
                if len(x) == rounds + 1:
                    periods += 1
                    for k in range(rounds + 1):
                        sums[k] += x[k]
    print("%d periods; team objective summed after plan() and rounds 1-%d: %s" % (periods, rounds, sums))
    ok = periods > 0 and all(sums[k] >= sums[k - 1] for k in range(1, rounds + 1))
    print("PASS" if ok else "FAIL: a round made the team objective worse on average")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
