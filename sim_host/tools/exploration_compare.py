#!/usr/bin/env python3
"""The exploration objectives compared (a benchmark: it reports, it never fails on a number):
target assignment and CGO (`eta_sim --method cgo,intdirtgt`) under each --preset, on generated
scenarios (`random:SEED:layout=L`) for PERIODS periods, summed over the scenarios. A preset
sets both: the ETA robots' E and CGO's (new-ground: CGO over the group's united memory).

Columns: targets covered by target assignment and by CGO, target assignment against the CGO of
the default preset and of its own preset, targets known (sensed by some robot at the start of
a period) as a share of the target-periods (targets x periods), and violations.

usage: exploration_compare.py ETA_SIM [--seeds N] [--first-seed S] [--periods N] [--layouts L,..]
                              [--presets P,..] [--rounds R] [--jobs J]
prints a markdown table."""
import argparse
import concurrent.futures
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import quality  # noqa: E402


def one(sim, seed, layout, preset, periods, rounds, tmp):
    out = os.path.join(tmp, "%s_%d_%s_%d.json" % (layout, seed, preset, rounds))
    d, _ = quality.run_document(sim, "random:%d:layout=%s" % (seed, layout), "cgo,intdirtgt", periods, rounds, out,
                                extra=["--preset", preset])
    res = {}
    for m in d["methods"]:
        res[m["name"]] = {"covered": sum(m["covered"]), "known": sum(m["known"]), "violations": m["violations"],
                          "objective": sum(m["objective"])}
    res["target_periods"] = d["target_periods"]
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sim")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--periods", type=int, default=20)
    ap.add_argument("--layouts", default="clustered,spread")
    ap.add_argument("--presets", default="default,new-ground")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    presets = a.presets.split(",")
    jobs = {}
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        for layout in a.layouts.split(","):
            for seed in range(a.first_seed, a.first_seed + a.seeds):
                for p in presets:
                    jobs[(layout, seed, p)] = ex.submit(one, a.sim, seed, layout, p, a.periods, a.rounds, tmp)
        res = {k: f.result() for k, f in jobs.items()}
    print("| layout | preset | TA covered | CGO covered | TA of the first preset.s CGO | TA of own CGO | TA known | CGO known | violations |")
    print("|---|---|---|---|---|---|---|---|---|")
    for layout in a.layouts.split(","):
        seeds = range(a.first_seed, a.first_seed + a.seeds)
        base_cgo = sum(res[(layout, s, presets[0])]["cgo"]["covered"] for s in seeds)
        for p in presets:
            ta = sum(res[(layout, s, p)]["intdirtgt"]["covered"] for s in seeds)
            cg = sum(res[(layout, s, p)]["cgo"]["covered"] for s in seeds)
            kn = sum(res[(layout, s, p)]["intdirtgt"]["known"] for s in seeds)
            kc = sum(res[(layout, s, p)]["cgo"]["known"] for s in seeds)
            tp = sum(res[(layout, s, p)]["target_periods"] for s in seeds)
            v = sum(res[(layout, s, p)][m]["violations"] for s in seeds for m in ("cgo", "intdirtgt"))
            print("| %s | %s | %d | %d | %.2f | %.2f | %.0f%% | %.0f%% | %d |" % (layout, p, ta, cg, ta / max(1, base_cgo), ta / max(1, cg),
                                                                      100.0 * kn / max(1, tp), 100.0 * kc / max(1, tp), v))


if __name__ == "__main__":
    main()
