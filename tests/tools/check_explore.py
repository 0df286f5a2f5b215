#!/usr/bin/env python3
"""The new-ground E and the exploring settings explore: on generated scenarios (eta_sim --scenario
random:SEED, target assignment, 20 periods), each ends with more of the box explored (mean share,
by at least MIN_POINTS percentage points), knows more targets and covers more than the default
(the paper's E over the closest stored squares), with no violation in any; every new-ground
local MILP fits NewGroundConfig's capacity (no shrink). They are the quality
benchmark's new-ground and exploring rows (sim_host/tools/quality.py: --preset new-ground; the
paper's E over the explored grid's largest rectangles in reach, grown by the sensing square).
Deterministic: the same binary gives the same verdict on an idle and on a busy machine.

usage: check_explore.py ETA_SIM [SEEDS] [MIN_POINTS]"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "sim_host", "tools"))
from quality import RUN, run  # noqa: E402  (the quality benchmark's exploring row and runner)


def totals(sim, seed, extra, out):
    m, _, box = run(sim, "random:%d" % seed, "intdirtgt", 20, 1, out, extra=extra)
    return dict(covered=sum(m["covered"]), known=sum(m["known"]), share=m["explored_area"][-1] / box,
                violations=m["violations"], shrinks=m["shrinks"])


def main():
    sim = sys.argv[1]
    seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    min_points = float(sys.argv[3]) if len(sys.argv) > 3 else 5.0
    rows = {"default": [], "new-ground": [], "exploring": []}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run.json")
        for seed in range(1, seeds + 1):  # a failing run exits with quality's message (no PASS)
            rows["default"].append(totals(sim, seed, [], out))
            rows["new-ground"].append(totals(sim, seed, ["--preset", "new-ground"], out))
            rows["exploring"].append(totals(sim, seed, RUN["intdirtgt-explore"][1], out))
    total = {}
    for name, rs in rows.items():
        total[name] = dict(covered=sum(r["covered"] for r in rs), known=sum(r["known"] for r in rs),
                           share=100.0 * sum(r["share"] for r in rs) / len(rs),
                           violations=sum(r["violations"] for r in rs), shrinks=sum(r["shrinks"] for r in rs))
        t = total[name]
        print("%-10s %d scenarios x 20 periods: covered %d known %d explored at the end %.1f%% of the box, violations %d, local MILPs shrunk %d"
              % (name, len(rs), t["covered"], t["known"], t["share"], t["violations"], t["shrinks"]))
    d = total["default"]
    problems = []
    for name in ("new-ground", "exploring"):
        e = total[name]
        if e["share"] < d["share"] + min_points:
            problems.append("%s explored %.1f%% is not %.1f points above the default's %.1f%%" % (name, e["share"], min_points, d["share"]))
        if e["known"] <= d["known"]:
            problems.append("%s knows %d targets, the default %d" % (name, e["known"], d["known"]))
        if e["covered"] <= d["covered"]:
            problems.append("%s covers %d targets, the default %d" % (name, e["covered"], d["covered"]))
        if e["violations"]:
            problems.append("%s: violations" % name)
    # The new-ground preset plans in NewGroundConfig's MILP memory (fewer columns): every local
    # MILP fits it.
    if total["new-ground"]["shrinks"]:
        problems.append("new-ground: %d local MILPs shrunk to fit NewGroundConfig" % total["new-ground"]["shrinks"])
    if d["violations"]:
        problems.append("default: violations")
    print("PASS" if not problems else "FAIL: " + "; ".join(problems))
    return 0 if not problems else 1


if __name__ == "__main__":
    sys.exit(main())
