#!/usr/bin/env python3
"""The allocation-quality benchmark (`make quality`; a benchmark: it reports, it never fails on a
number): every method on SEEDS generated scenarios (`eta_sim --scenario random:SEED`) for PERIODS
periods, then target assignment with 1..5 exchange rounds on the same scenarios.

Per method, summed over scenarios and periods: targets covered and known (also as a share of the
target-periods: targets present summed over the periods), robot pairs connected
(C) and apart (A), robot-rectangle pairs outside the explored union (E), the area any robot's
sensing square has covered (eta_sim's ground-truth raster) as a share of the box, conflicts, violations, planning time (median per robot and period;
CGO: per period), solves by status. Coverage is also given as a fraction of CGO's, with CGO's
fraction of proven group solves.

CGO is the baseline: its group solves get --cgo-nodes (default 300, as eta_sim); the tables say how many it
proved, on how many the covered-target term T is proven (the bound's T level equals the
incumbent's: with lexicographic weights no solution covers more targets), and its remaining gaps.
Each method's team objective (exact evaluator, summed over periods) is also given as a fraction of CGO's.
The rounds table also counts, paired over the scenarios, those where a number of rounds covers
more / fewer targets, and reaches a higher / lower team objective, than one round.
Within a period (the most rounds, --cgo-reference): the team objective of the plans after plan() and
after each round, against CGO's plan for the same world.

usage: quality.py ETA_SIM OUTDIR [--seeds N] [--periods N] [--rounds-max R] [--cgo-nodes N]
writes OUTDIR/quality.json, OUTDIR/quality.md (docs/benchmarks.md's tables, through scripts/results.py) and OUTDIR/quality.svg"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

METHODS = ["cgo", "int", "dir", "intdir", "intdirtgt", "intdirtgt-explore", "cgo-new-ground", "intdirtgt-new-ground"]
LONG = {"cgo": "CGO", "int": "ETA w/Int.", "dir": "ETA w/Dir.", "intdir": "ETA w/Int.Dir.", "intdirtgt": "ETA w/Int.Dir.Tgt",
        "intdirtgt-explore": "ETA w/Int.Dir.Tgt, exploring", "cgo-new-ground": "CGO, new ground",
        "intdirtgt-new-ground": "ETA w/Int.Dir.Tgt, new ground"}
# eta_sim's --method and options per row: the exploring row is target assignment with the opt-in
# that explores most, planner::exploring_settings() (the explored grid's rectangles in reach, grown
# by the sensing square, E of every local robot: explore_sweep.py); the new-ground rows are CGO
# and target assignment with the new-ground E (--preset new-ground: both solve the same objective).
RUN = {m: (m, []) for m in METHODS}
RUN["intdirtgt-explore"] = ("intdirtgt", ["--preset", "exploring"])
RUN["cgo-new-ground"] = ("cgo", ["--preset", "new-ground"])
RUN["intdirtgt-new-ground"] = ("intdirtgt", ["--preset", "new-ground"])
# The CGO each row is compared with: the one solving the same objective.
REFERENCE = {m: ("cgo-new-ground" if m.endswith("new-ground") else "cgo") for m in METHODS}


def run_document(sim, scenario, methods, periods, rounds, out, cgo_nodes=300, reference=False, extra=()):
    """One eta_sim run of `methods` (comma-separated) on `scenario`: its whole --json document and
    the number of warnings it printed. Exits with eta_sim's error when the run fails."""
    cmd = [sim, "--scenario", scenario, "--method", methods, "--steps", str(periods), "--rounds", str(rounds),
           "--cgo-nodes", str(cgo_nodes), "--json", out, "--quiet"] + (["--cgo-reference"] if reference else []) + list(extra)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("quality: %s failed (%d): %s" % (" ".join(cmd), r.returncode, r.stderr.strip()[-400:]))
    with open(out) as fh:
        return json.load(fh), r.stderr.count("warning:")


def run(sim, scenario, method, periods, rounds, out, cgo_nodes=300, reference=False, extra=()):
    """One method's run: its result (with the scenario's target_periods: targets present summed
    over the periods), the warnings printed and the box's area [m^2]."""
    d, warnings = run_document(sim, scenario, method, periods, rounds, out, cgo_nodes, reference, extra)
    b = d["box"]
    m = d["methods"][0]
    m["target_periods"] = d["target_periods"]
    m["target_periods_reachable"] = d["target_periods_reachable"]
    return m, warnings, (b[2] - b[0]) * (b[3] - b[1])


def paired(per, base):
    """Scenarios where `per` is above / below `base` (lists over the same scenarios)."""
    return sum(1 for a, b in zip(per, base) if a > b), sum(1 for a, b in zip(per, base) if a < b)


def tables(result):
    """The markdown tables of a quality.json (docs/benchmarks.md includes them through scripts/results.py)."""
    lines = ["| method (%d scenarios x %d periods) | covered | of CGO's (same E) | team objective of CGO's (same E) | known | known of the target-periods | covered of known | connected (C) | apart (A) | outside (E) | explored: mean over the periods / at the end (share of the box) | conflicts | violations | plan time median | solves (optimal / all) | invalid_input |"
             % (result["seeds"], result["periods"]), "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in METHODS:
        t = result["methods"][m]
        st = t["status"]
        lines.append("| %s | %d | %s | %s | %d | %.1f%% | %.1f%% | %d | %d | %d | %.1f%% / %.1f%% | %d | %d | %s | %d / %d | %d |" % (
            LONG[m], t["covered"], "%.2f" % t["covered_vs_cgo"] if t["covered_vs_cgo"] is not None else "-",
            "%.3f" % t["objective_vs_cgo"] if t["objective_vs_cgo"] is not None else "-", t["known"],
            100.0 * t["known"] / t["target_periods"] if t["target_periods"] else 0,
            100.0 * t["covered"] / t["known"] if t["known"] else 0,
            t["connected"], t["apart"], t["outside"], 100 * t["area"] / t["box"] if t["box"] else 0,
            100 * statistics.mean(t["final"]) if t["final"] else 0, t["conflicts"], t["violations"],
            ("%.1f ms/period" % (t["plan_time_us_median"] / 1000)) if m.startswith("cgo") else ("%.2f ms/robot" % (t["plan_time_us_median"] / 1000)),
            st.get("optimal", 0), sum(st.values()), st.get("invalid_input", 0)))
    lines.append("")
    c = result["cgo"]
    lines.append("CGO (%d nodes per group solve) proved %d of its %d group solves optimal; on %d of them (%.1f%%) the covered-target "
                 "term is proven (no solution covers more targets); %d ended without an incumbent; relative gap of the unproven ones: median %s, max %s."
                 % (c["nodes"], c["proven"], c["solves"], c["t_proven"], 100.0 * c["t_proven"] / max(1, c["solves"]), c["no_incumbent"],
                    "%.2g" % c["gap_median"] if c["gap_median"] is not None else "-",
                    "%.2g" % c["gap_max"] if c["gap_max"] is not None else "-"))
    lines.append("")
    k = result["known_ceiling"]
    lines.append("No method can know more than %d of the %d target-periods (%.1f%%): those where the target is within some robot's "
                 "sensing range of a point the robot could reach from its start at its speed (L1, obstacles ignored), as an oracle "
                 "that knows where every target goes would (eta_sim's target_periods_reachable)."
                 % (k["reachable"], k["target_periods"], 100.0 * k["reachable"] / max(1, k["target_periods"])))
    lines.append("")
    lines.append("| exchange rounds (target assignment) | covered | scenarios covering more / fewer than with 1 round | known | team objective (exact evaluator, sum) | scenarios higher / lower than with 1 round | new ground: covered | more / fewer | known | team objective | higher / lower |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|")
    one, one_g = result["rounds"][0], result["rounds_new_ground"][0]

    def cells(r, base):
        more, fewer = paired(r["per_scenario_covered"], base["per_scenario_covered"])
        higher, lower = paired(r["per_scenario_objective"], base["per_scenario_objective"])
        return "%d | %d / %d | %d | %d | %d / %d" % (r["covered"], more, fewer, r["known"], r["objective"], higher, lower)

    for r, g in zip(result["rounds"], result["rounds_new_ground"]):
        lines.append("| %d | %s | %s |" % (r["rounds"], cells(r, one), cells(g, one_g)))
    lines.append("")
    ap = result["after_plan"]
    lines.append("| within a period (%d periods, %d rounds): after round | better than before | equal | worse | back to two rounds before | team objective, mean over the periods (after plan(): %.0f) | of CGO's on the same world (after plan(): %.3f) | periods below 95%% of CGO's (after plan(): %d) |"
                 % (result["periods_measured"], result["rounds_max"], ap["mean_objective"], ap["of_cgo"], ap["below_95_of_cgo"]))
    lines.append("|---|---|---|---|---|---|---|---|")
    for c in result["convergence"]:
        lines.append("| %d | %d | %d | %d | %d | %.0f | %.3f | %d |" % (c["round"], c["better"], c["equal"], c["worse"], c["two_cycles"],
                                                             c["mean_objective"], c["of_cgo"], c["below_95_of_cgo"]))
    return lines


def plot(result):
    """The bar chart of a quality.json: targets covered and known per method (SVG text)."""
    W, H, L, B = 96 * len(METHODS) + 80, 320, 60, 56
    hi = max(max(result["methods"][m]["known"] for m in METHODS), 1)
    bw = (W - L - 20) / len(METHODS)
    svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="11">' % (W, H),
           '<rect width="100%" height="100%" fill="#fff"/>',
           '<text x="%d" y="16" font-weight="bold">targets covered (dark) and known (light), %d scenarios x %d periods</text>'
           % (L, result["seeds"], result["periods"]),
           '<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="#000"/>' % (L, H - B, W - 10, H - B),
           '<line x1="%d" y1="24" x2="%d" y2="%d" stroke="#000"/>' % (L, L, H - B),
           '<text x="%d" y="%d" text-anchor="end">%d</text>' % (L - 4, 30, hi), '<text x="%d" y="%d" text-anchor="end">0</text>' % (L - 4, H - B)]
    for k, m in enumerate(METHODS):
        t = result["methods"][m]
        x = L + 10 + k * bw
        for value, colour, off in ((t["known"], "#c6dbef", 0), (t["covered"], "#2171b5", bw * 0.25)):
            h = (H - B - 30) * value / hi
            svg.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="%s"/>' % (x + off, H - B - h, bw * 0.5, h, colour))
        name, _, variant = LONG[m].partition(", ")  # the variant on a second line
        svg.append('<text x="%.1f" y="%d" text-anchor="middle" font-size="10">%s</text>' % (x + bw * 0.5, H - B + 13, name))
        if variant:
            svg.append('<text x="%.1f" y="%d" text-anchor="middle" font-size="10">%s</text>' % (x + bw * 0.5, H - B + 25, variant))
        svg.append('<text x="%.1f" y="%d" text-anchor="middle">%d / %d</text>' % (x + bw * 0.5, H - B + 40, t["covered"], t["known"]))
    svg.append("</svg>")
    return "\n".join(svg) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sim")
    ap.add_argument("out")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--periods", type=int, default=20)
    ap.add_argument("--rounds-max", type=int, default=5)
    ap.add_argument("--cgo-nodes", type=int, default=300)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    tmp = os.path.join(a.out, "run.json")
    t0 = time.monotonic()
    totals = {m: dict(covered=0, known=0, target_periods=0, connected=0, apart=0, outside=0, objective=0, area=0.0, box=0.0, final=[], conflicts=0,
                      violations=0, warnings=0, status={}, times=[]) for m in METHODS}
    cgo_gaps = []        # relative gap of every CGO group solve with an incumbent, not proven
    cgo_t_proven = 0     # ... whose covered-target level is proven
    cgo_no_incumbent = 0
    per_scenario = []
    ceiling = {"target_periods": 0, "reachable": 0}  # the most any method could know (eta_sim's target_periods_reachable)
    for seed in range(1, a.seeds + 1):
        sc = "random:%d" % seed
        row = {"scenario": sc}
        for m in METHODS:
            r, warnings, box = run(a.sim, sc, RUN[m][0], a.periods, 1, tmp, a.cgo_nodes, extra=RUN[m][1])
            t = totals[m]
            t["covered"] += sum(r["covered"])
            t["known"] += sum(r["known"])
            t["target_periods"] += r["target_periods"]
            if m == METHODS[0]:
                ceiling["target_periods"] += r["target_periods"]
                ceiling["reachable"] += r["target_periods_reachable"]
            t["connected"] += sum(r["connected"])
            t["apart"] += sum(r["apart"])
            t["outside"] += sum(r["outside"])
            t["objective"] += sum(r["objective"])
            t["area"] += sum(r["explored_area"])
            t["box"] += box * a.periods
            t["final"].append(r["explored_area"][-1] / box)
            t["conflicts"] += r["conflicts"]
            t["violations"] += r["violations"]
            t["warnings"] += warnings
            for g in r["solves"]:
                t["status"][g["status"]] = t["status"].get(g["status"], 0) + 1
                if m == "cgo":
                    if g["gap"] is None:
                        cgo_no_incumbent += 1
                        continue
                    hi, lo = max(g["objective"], g["bound"]), min(g["objective"], g["bound"])
                    if g["status"] != "optimal":
                        cgo_gaps.append(g["gap"] / max(1.0, abs(g["objective"])))
                    # Lexicographic: objective = alpha T + (lower terms < alpha). T is proven when no
                    # solution within the bound can reach the next T level.
                    if g["status"] == "optimal" or (g["alpha"] > 0 and int(hi // g["alpha"]) == int(lo // g["alpha"])):
                        cgo_t_proven += 1
            t["times"].append(r["plan_time_us_median"])
            row[m] = sum(r["covered"])
        per_scenario.append(row)
        print("quality: %s done (%.0f s)" % (sc, time.monotonic() - t0), file=sys.stderr)
    rounds = []
    rounds_new_ground = []  # the same with the new-ground E
    within = []  # with the most rounds: the team objective of the plans after plan() and each round, per step
    reference = []  # ... and of CGO's plan for the same world
    for rr in range(1, a.rounds_max + 1):
        for preset, out_rows in ((None, rounds), ("new-ground", rounds_new_ground)):
            entry = {"rounds": rr, "covered": 0, "known": 0, "objective": 0, "per_scenario_covered": [], "per_scenario_objective": []}
            for seed in range(1, a.seeds + 1):
                measure_within = preset is None and rr == a.rounds_max
                r, _, _ = run(a.sim, "random:%d" % seed, "intdirtgt", a.periods, rr, tmp, a.cgo_nodes, measure_within,
                              extra=["--preset", preset] if preset else ())
                entry["covered"] += sum(r["covered"])
                entry["known"] += sum(r["known"])
                entry["objective"] += sum(r["objective"])
                entry["per_scenario_covered"].append(sum(r["covered"]))
                entry["per_scenario_objective"].append(sum(r["objective"]))
                if measure_within:
                    for x, c in zip(r["round_objective"], r["cgo_objective"]):
                        if len(x) == rr + 1 and c > 0:
                            within.append(x)
                            reference.append(c)
            out_rows.append(entry)
    # Convergence within a period: after round r, better / equal / worse than after round r-1;
    # two-cycles (the objective after r equals the one after r-2 and differs from r-1).
    conv = []
    for r in range(1, a.rounds_max + 1):
        better = sum(1 for x in within if x[r] > x[r - 1])
        worse = sum(1 for x in within if x[r] < x[r - 1])
        cycles = sum(1 for x in within if r >= 2 and x[r] == x[r - 2] and x[r] != x[r - 1])
        mean = statistics.mean(x[r] for x in within) if within else 0
        of_cgo = sum(x[r] for x in within) / sum(reference) if reference else 0
        below = sum(1 for x, c in zip(within, reference) if x[r] < 0.95 * c)
        conv.append({"round": r, "better": better, "equal": len(within) - better - worse, "worse": worse, "two_cycles": cycles,
                     "mean_objective": mean, "of_cgo": of_cgo, "below_95_of_cgo": below})
        print("quality: rounds %d done (%.0f s)" % (rr, time.monotonic() - t0), file=sys.stderr)
    result = {"seeds": a.seeds, "periods": a.periods, "seconds": round(time.monotonic() - t0, 1), "methods": {}, "rounds": rounds,
              "rounds_new_ground": rounds_new_ground,
              "convergence": conv, "periods_measured": len(within), "known_ceiling": ceiling,
              "per_scenario": per_scenario}
    cgo = totals["cgo"]
    cgo_proven = cgo["status"].get("optimal", 0)
    cgo_solves = sum(cgo["status"].values())
    for m in METHODS:
        t = totals[m]
        result["methods"][m] = {k: v for k, v in t.items() if k != "times"}
        result["methods"][m]["plan_time_us_median"] = statistics.median(t["times"]) if t["times"] else 0
        ref = totals[REFERENCE[m]]
        result["methods"][m]["covered_vs_cgo"] = t["covered"] / ref["covered"] if ref["covered"] else None
        result["methods"][m]["objective_vs_cgo"] = t["objective"] / ref["objective"] if ref["objective"] else None
    cgo_gaps.sort()
    result["cgo"] = {"nodes": a.cgo_nodes, "solves": cgo_solves, "proven": cgo_proven, "t_proven": cgo_t_proven,
                     "no_incumbent": cgo_no_incumbent,
                     "gap_median": cgo_gaps[len(cgo_gaps) // 2] if cgo_gaps else None, "gap_max": cgo_gaps[-1] if cgo_gaps else None}
    result["after_plan"] = {"mean_objective": statistics.mean(x[0] for x in within) if within else 0,
                            "of_cgo": sum(x[0] for x in within) / sum(reference) if reference else 0,
                            "below_95_of_cgo": sum(1 for x, c in zip(within, reference) if x[0] < 0.95 * c)}
    result["rounds_max"] = a.rounds_max
    with open(os.path.join(a.out, "quality.json"), "w") as fh:
        json.dump(result, fh, indent=1)
    lines = tables(result)
    with open(os.path.join(a.out, "quality.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    with open(os.path.join(a.out, "quality.svg"), "w") as fh:
        fh.write(plot(result))
    print("quality: %.0f s; tables in %s/quality.md, plot %s/quality.svg" % (time.monotonic() - t0, a.out, a.out), file=sys.stderr)


if __name__ == "__main__":
    main()
