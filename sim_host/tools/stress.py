#!/usr/bin/env python3
"""World stress: worlds past every capacity of the planner, under eta's default trap handler.

Every run is `eta_sim --trap-on-assert` (a failed eta check traps, as on a robot) on a seeded
world that exceeds the planners' stores: more targets than ETA_MAX_TARGETS that appear and
leave, more obstacles and explored squares than the stores hold, more robots in radio range of
each other than the peer table, with loss and robot faults. A run passes when it does not trap
or stop (exit 0), has no invariant violation, plans every period (every step recorded, not
partial) and counts its overflows in the JSON.

  stress.py ETA_SIM OUT_DIR --case NAME   one world of the ctest selection (eta.sim.stress_*)
  stress.py ETA_SIM OUT_DIR [--seeds N]   every world and seed: the `make stress` report
                                           (OUT_DIR/stress.md and stress.json)
"""
import json
import os
import subprocess
import sys
import time

# name: (scenario with {seed}, methods, steps, extra flags). "all" runs the four ETA methods for
# `steps` periods and CGO (a central solve of every group of up to 16 robots: seconds per period)
# for CGO_STEPS periods at CGO_NODES nodes per group solve.
# The ctest cases run seed 1 of CTEST; `make stress` runs every world for each seed.
CGO_STEPS = 10
CGO_NODES = 20
WORLDS = {
    # 32 robots in a 4 x 4 m corner of a 14 x 14 m box: each hears all others (peer table full),
    # 40 targets that come and go, explored squares past the store.
    "crowd": ("random:{seed}:robots=32,width=14,height=14,obstacles=6,targets=40,explored=40,churn=1,layout=clustered",
              "all", 100, ["--loss", "bernoulli:0.1", "--fault", "crash:3@20", "--fault", "restart:5@30",
                           "--fault", "silent:7@40", "--fault", "skew:9"]),
    # 64 robots spread over 40 x 40 m with 40 obstacles (the store holds 16), 64 targets.
    "warehouse": ("random:{seed}:robots=48,width=36,height=36,obstacles=36,targets=64,explored=64,churn=1,layout=spread",
                  "all", 100, ["--loss", "burst:0.05,0.3", "--loss", "dup:0.05", "--fault", "crash:11@15",
                               "--fault", "restart:12@25"]),
    # The scaling scenario at 64 robots: 32 targets (twice the store), clusters of 4.
    "generated64": ("generated:64:{seed}", "intdirtgt", 100, ["--loss", "distance:0.3", "--fault", "crash:2@50"]),
    # Larger teams, for the report only.
    "generated256": ("generated:256:{seed}", "intdirtgt", 100, ["--loss", "bernoulli:0.1"]),
    "generated1024": ("generated:1024:{seed}", "intdirtgt", 20, []),
}
CTEST = ["crowd", "warehouse", "generated64"]


def run_one(sim, out_dir, tag, scenario, method, steps, seed, extra, problems):
    """One eta_sim run under the trap handler. @return its JSON (None when none was written)."""
    json_file = os.path.join(out_dir, tag + ".json")
    if os.path.exists(json_file):
        os.remove(json_file)
    cmd = [sim, "--scenario", scenario, "--method", method, "--steps", str(steps), "--seed", str(seed),
           "--trap-on-assert", "--quiet", "--json", json_file] + extra
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        what = {3: "invariant violations", 4: "stopped early"}.get(p.returncode, "")
        if p.returncode < 0 or p.returncode >= 128:
            what = f"killed by signal {-p.returncode if p.returncode < 0 else p.returncode - 128} (a trap is SIGILL 4)"
        problems.append(f"{method}: exit status {p.returncode} {what}: {p.stderr.strip()[-400:]}")
    if not os.path.exists(json_file):
        problems.append(f"{method}: no JSON written")
        return None
    with open(json_file) as f:
        j = json.load(f)
    if j.get("partial"):
        problems.append(f"{method}: partial run")
    return j


def run(sim, out_dir, name, seed):
    spec, method, steps, extra = WORLDS[name]
    scenario = spec.format(seed=seed)
    tag = f"{name}_seed{seed}"
    t0 = time.monotonic()
    problems = []
    runs = [(method if method != "all" else "int,dir,intdir,intdirtgt", steps)]
    if method == "all":
        runs.append(("cgo", CGO_STEPS))
    row = {"world": name, "seed": seed, "scenario": scenario, "methods": []}
    for k, (methods, periods) in enumerate(runs):
        flags = extra + (["--cgo-nodes", str(CGO_NODES)] if methods == "cgo" else [])
        j = run_one(sim, out_dir, f"{tag}_{k}", scenario, methods, periods, seed, flags, problems)
        for m in (j["methods"] if j else []):
            o = m.get("overflow")
            if o is None:
                problems.append(f"{m['name']}: no overflow counts in the JSON")
                continue
            if m["violations"]:
                problems.append(f"{m['name']}: {m['violations']} violations")
            if len(m["covered"]) != periods:
                problems.append(f"{m['name']}: {len(m['covered'])} of {periods} periods")
            row["methods"].append({"name": m["name"], "violations": m["violations"], "periods": len(m["covered"]),
                                   "covered": sum(m["covered"]), "known": sum(m["known"]),
                                   "unsolved": sum(m["unsolved"]), "blocked": m["blocked"], "overflow": o})
    eta = [r for r in row["methods"] if r["name"] != "cgo"]
    if eta and not any(r["overflow"]["total"] > 0 for r in eta):
        problems.append("no ETA overflow counted: the world does not exceed a store")
    row["seconds"] = round(time.monotonic() - t0, 1)
    row["problems"] = problems
    return row


def overflow_text(o):
    keys = ["targets_replaced", "targets_dropped", "obstacles_replaced", "obstacles_dropped", "explored_dropped",
            "peers_replaced", "peers_dropped", "sensing_unshared", "cgo_targets_left_out", "cgo_obstacles_left_out",
            "cgo_groups_split"]
    return ", ".join(f"{k} {o[k]}" for k in keys if o.get(k))


def tables(rows):
    """The summary of a stress.json: per world and method, over its seeds (docs/reliability.md shows it
    through scripts/results.py)."""
    summary = ["| world | robots | method | seeds x periods | violations | failed runs | covered / known | overflows counted (min-max per run) |",
               "|---|---|---|---|---|---|---|---|"]
    for name in WORLDS:
        mine = [r for r in rows if r["world"] == name]
        if not mine:
            continue
        robots = WORLDS[name][0].split("robots=")[1].split(",")[0] if "robots=" in WORLDS[name][0] else \
            WORLDS[name][0].split(":")[1]
        for method in ["int", "dir", "intdir", "intdirtgt", "cgo"]:
            ms = [m for r in mine for m in r["methods"] if m["name"] == method]
            if not ms:
                continue
            totals = [m["overflow"]["total"] for m in ms]
            bad = sum(1 for r in mine if r["problems"])
            summary.append(f"| {name} | {robots} | {method} | {len(ms)} x {ms[0]['periods']} | {sum(m['violations'] for m in ms)} | "
                           f"{bad} | {sum(m['covered'] for m in ms):,} / {sum(m['known'] for m in ms):,} | "
                           f"{min(totals):,}-{max(totals):,} |")
    return summary


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    sim, out_dir = args[0], args[1]
    os.makedirs(out_dir, exist_ok=True)
    if "--case" in args:
        name = args[args.index("--case") + 1]
        if name not in WORLDS:
            sys.exit(f"unknown world {name} ({', '.join(WORLDS)})")
        row = run(sim, out_dir, name, 1)
        for m in row["methods"]:
            print(f"{name} {m['name']}: {m['periods']} periods, 0 violations, covered {m['covered']}/{m['known']}, "
                  f"unsolved {m['unsolved']}, overflow {m['overflow']['total']} ({overflow_text(m['overflow'])})")
        if row["problems"]:
            sys.exit(f"FAIL: stress {name}: " + "; ".join(row["problems"]))
        print(f"OK: stress {name} ({row['scenario']}), {row['seconds']} s")
        return
    seeds = int(args[args.index("--seeds") + 1]) if "--seeds" in args else 3
    rows = []
    for name in WORLDS:
        for seed in range(1, (seeds if not name.startswith("generated") or name == "generated64" else 1) + 1):
            row = run(sim, out_dir, name, seed)
            print(f"{name} seed {seed}: {'FAIL ' + '; '.join(row['problems']) if row['problems'] else 'ok'} "
                  f"({row['seconds']} s)", flush=True)
            rows.append(row)
    with open(os.path.join(out_dir, "stress.json"), "w") as f:
        json.dump(rows, f, indent=1)
    lines = ["| world | seed | method | periods | violations | covered / known | unsolved | overflow counted | s |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        for m in r["methods"]:
            lines.append(f"| {r['world']} | {r['seed']} | {m['name']} | {m['periods']} | {m['violations']} | "
                         f"{m['covered']} / {m['known']} | {m['unsolved']} | {m['overflow']['total']} | {r['seconds']} |")
    failed = [r for r in rows if r["problems"]]
    summary = tables(rows)
    lines = summary + ["", "Every run:", ""] + lines
    lines.append("")
    lines.append(f"{len(rows)} runs, {len(failed)} failed" + "".join(
        f"\n- {r['world']} seed {r['seed']}: {'; '.join(r['problems'])}" for r in failed))
    with open(os.path.join(out_dir, "stress.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(summary))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
