#!/usr/bin/env python3
"""eta's published figures: measured, kept as JSON in docs/results/, written into the pages.

Every figure in README.md and docs/*.md that comes from a measurement sits in a generated block:

    <!-- results:NAME -->
    ...written by this script, never by hand...
    <!-- /results:NAME -->

usage:
  results.py measure-mcu PRESET BUILD OUT.json   footprint, stack and replays of an MCU build
  results.py measure-host BUILD OUT.json          the paper run and the solver's instances (host)
  results.py bench BUILD OUT.json                 eta_bench: host planning times and scaling (timing)
  results.py solver-stages BUILD OUT.json         eta_milp's stage mixes on MIPLIB 3 (about 15 minutes)
  results.py capacity-quality ETA_SIM OUT.json    target assignment per capacity rung, 20 x 20
  results.py render [--check] [PAGE ...]          writes every block from docs/results/*.json into
                                                  README.md and docs/*.md (or the PAGEs given)
                                                  (--check: fails, with a diff, where a page differs)
  results.py check-build PRESET BUILD             measures BUILD and fails where a deterministic
                                                  figure differs from docs/results/PRESET.json

`make results` runs them all (docs/benchmarks.md says what each measures). A JSON file holds
"measured" (deterministic: sizes, stacks, instruction counts, node counts, trace hashes; ctest
re-measures them) and "timing" (wall clock on the machine that ran `make results`; not checked).
"""
import difflib
import glob
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, "docs", "results")
PAGES = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
sys.path.insert(0, os.path.join(ROOT, "sim_host", "tools"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))

# The MCU presets whose figures are published: preset -> (QEMU target of qemu-mcu.sh, label).
MCUS = {"cortex-m4f": ("m4", "Cortex-M4F (mps2-an386)"), "cortex-m7": ("m7", "Cortex-M7 (mps2-an500)"),
        "rv32imac": ("rv32", "RV32IMAC (virt)")}
# The capacity ladder (lib/include/eta/planner/planner.hpp): Config, file suffix, eta_sim --capacity.
RUNGS = [("DefaultConfig", "", "default"), ("MediumConfig", "_medium", "medium"), ("SmallConfig", "_small", "small")]
# The host tools whose --help the pages show (blocks help-TOOL).
TOOLS = ["eta_sim", "eta_milp", "eta_local_vs_cbc", "eta_node", "eta_team", "eta_bench"]


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit("results: %s failed (%d):\n%s" % (" ".join(cmd), r.returncode, (r.stdout + r.stderr)[-2000:]))
    return r.stdout


def cache_value(build, key):
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith(key + ":"):
                return line.split("=", 1)[1].strip()
    sys.exit("results: %s not in %s/CMakeCache.txt" % (key, build))


def sizes(size_tool, image):
    """text, data, bss [bytes] of an ELF image (Berkeley format)."""
    out = run([size_tool, image]).splitlines()[1].split()
    return {"text": int(out[0]), "data": int(out[1]), "bss": int(out[2])}


def replay(mcu, image):
    """The planner replay's figures (benchmarks/mcu/bench_planner.cpp) under QEMU -icount."""
    out = run([os.path.join(ROOT, "scripts", "qemu-mcu-icount.sh"), mcu, image])
    m = re.search(r"planning calls (\d+), outputs bit-identical to the host: (\d+), mismatches (\d+)", out)
    p = re.search(r"per planning call \(plan \+ exchange \+ update\): median (\d+) p90 (\d+) max (\d+)", out)
    f = re.search(r"frames sent per robot period ([\d.]+), bytes (\d+)", out)
    z = re.search(r"sizeof\(Planner<(\w+)>\) (\d+) bytes", out)
    u = re.search(r"budget unbounded: pivots per period max (\d+), scorings per period max (\d+)", out)
    if not (m and p and f and z and u):
        sys.exit("results: unexpected replay output of %s:\n%s" % (image, out[-2000:]))
    r = {"calls": int(m.group(1)), "bit_identical": int(m.group(2)), "instructions_median": int(p.group(1)),
         "instructions_p90": int(p.group(2)), "instructions_max": int(p.group(3)), "frames_per_robot_period": float(f.group(1)),
         "bytes_per_robot_period": int(f.group(2)), "sizeof_planner": int(z.group(2)),
         "pivots_max": int(u.group(1)), "scorings_max": int(u.group(2)), "budgets": []}
    for b in re.finditer(r"budget pivots (\d+) scorings (\d+): \w+ per planning call median (\d+) max (\d+); pivots max (\d+), "
                         r"scorings max (\d+), answers out of reach (\d+), same as unbounded (\d+) of (\d+)", out):
        v = [int(x) for x in b.groups()]
        r["budgets"].append({"pivots": v[0], "scorings": v[1], "instructions_median": v[2], "instructions_max": v[3],
                             "pivots_max": v[4], "scorings_max": v[5], "out_of_reach": v[6], "same_as_unbounded": v[7]})
    return r


def check_heuristic_call_site():
    """Stops unless lib/src/milp calls Settings::heuristic at exactly one place, inside
    BranchAndBound::node_heuristics (the depth stack() adds the position search at)."""
    sites = []
    for path in sorted(glob.glob(os.path.join(ROOT, "lib", "src", "milp", "*.[ch]pp"))):
        function = None
        for number, line in enumerate(open(path, encoding="utf-8"), 1):
            m = re.match(r"^\S.*BranchAndBound<T>::(\w+)\(", line)
            if m:
                function = m.group(1)
            if re.search(r"\bheuristic\(", line.split("//")[0]):
                sites.append((os.path.relpath(path, ROOT), number, function))
    if len(sites) != 1 or sites[0][2] != "node_heuristics":
        sys.exit("results.py: Settings::heuristic must be called once, in BranchAndBound::node_heuristics; found "
                 + ", ".join("%s:%d (in %s)" % site for site in sites))


def stack(build):
    """Worst-case stack [bytes] from scripts/stack_depth.py: the deepest planner phase in the call
    graph; milp::solve<float>; the position search the solver calls through a pointer
    (complete_lp_positions<float>, which the call graph does not see); and a bound on a planner
    phase with it: the phase's chain down to the frame that calls milp::solve (build_and_solve_local,
    or planner::solve_local_world where it is not inlined), plus solve's deepest chain down to the
    one place that calls Settings::heuristic (BranchAndBound::node_heuristics), plus the position
    search's."""
    # One .ci file per source of eta_core that still exists (a build tree keeps the files of
    # sources that were removed since; ctest takes the same list from eta_core's SOURCES).
    objdir = os.path.join(build, "lib", "CMakeFiles", "eta_core.dir")
    ci = sorted(c for c in glob.glob(os.path.join(objdir, "**", "*.ci"), recursive=True)
                if os.path.exists(os.path.join(ROOT, "lib", os.path.relpath(c, objdir)[:-3])))
    out = run([sys.executable, os.path.join(ROOT, "scripts", "stack_depth.py"), "library"] + ci)
    roots, chains, current = {}, {}, None
    for line in out.splitlines():
        m = re.match(r"^(\d+) bytes: (.*)$", line)
        if m:
            current = m.group(2)
            roots[current] = int(m.group(1))
            chains[current] = []
            continue
        f = re.match(r"^\s+(\d+)\s+(.*)$", line)
        if f and current is not None:
            chains[current].append((int(f.group(1)), f.group(2)))
    # The heuristic is called through a pointer from node_heuristics only: the bound below adds the
    # position search at that call's depth, so a second call site would make it too low.
    check_heuristic_call_site()
    to_heuristic = run([sys.executable, os.path.join(ROOT, "scripts", "stack_depth.py"), "--to",
                        "BranchAndBound<T>::node_heuristics() [with T = float]", "eta::milp::solve("] + ci)
    depths = [int(m.group(1)) for m in re.finditer(r"^(\d+) bytes: .*\[with T = float\]$", to_heuristic, re.M)]
    if not depths:
        sys.exit("results.py: stack_depth.py --to finds no chain from milp::solve<float> to node_heuristics "
                 "(renamed or inlined?); the stack bound needs it")
    solve_to_heuristic = max(depths)
    def worst(pred, what):
        found = [n for label, n in roots.items() if pred(label)]
        if not found:
            sys.exit("results.py: stack_depth.py reports no " + what)
        return max(found)
    planner = worst(lambda l: "eta::planner::PlannerCore::" in l.split("(")[0], "planner phase")
    solve = worst(lambda l: "eta::milp::solve(" in l and "[with T = float]" in l, "milp::solve<float>")
    heuristic = worst(lambda l: "eta::model::complete_lp_positions(" in l and "[with T = float]" in l,
                      "complete_lp_positions<float>")
    prefix = 0
    for label, chain in chains.items():
        if "PlannerCore::plan()" in label or "PlannerCore::update()" in label:
            depth = 0
            for n, frame in chain:  # to the deepest frame that may call milp::solve
                depth += n
                if "build_and_solve_local" in frame or "solve_local_world(" in frame:
                    prefix = max(prefix, depth)
    if prefix == 0:
        sys.exit("results.py: stack_depth.py finds no chain from plan() or update() to build_and_solve_local "
                 "(renamed?); the stack bound needs it")
    return {"planner_phase_max": planner, "solve_float": solve, "solve_to_heuristic_float": solve_to_heuristic,
            "position_search_float": heuristic, "planner_with_search_bound": prefix + solve_to_heuristic + heuristic}


def measure_mcu(preset, build):
    mcu = MCUS[preset][0]
    size_tool = cache_value(build, "ETA_MCU_SIZE")
    measured = {"preset": preset, "stack": stack(build), "rungs": {}}
    for name, suffix, _ in RUNGS:
        image = sizes(size_tool, os.path.join(build, "bin", "eta_mcu_image" + suffix))
        rep = replay(mcu, os.path.join(build, "bin", "eta_mcu_bench_planner" + suffix))
        measured["rungs"][name] = {"image": image, "replay": rep}
    # The paper run planned with new_ground_settings() on Planner<NewGroundConfig>.
    measured["new_ground"] = {"replay": replay(mcu, os.path.join(build, "bin", "eta_mcu_bench_planner_new_ground"))}
    return {"measured": measured}


def measure_host(build):
    """The paper run (5 periods, every method) and the solver on the shared instances."""
    sim = os.path.join(build, "bin", "eta_sim")
    tmp = os.path.join(build, "results_paper.json")
    run([sim, "--scenario", "paper", "--steps", "5", "--json", tmp, "--quiet"])
    with open(tmp) as f:
        d = json.load(f)
    methods, timing = [], []
    for m in d["methods"]:
        methods.append({"name": m["name"], "covered": m["covered"], "known": m["known"], "trace_hash": m["trace_hash"],
                        "violations": m["violations"], "conflicts": m["conflicts"],
                        "frames_per_robot_period": m["frames_per_robot_period"], "max_frame_bytes": m["max_frame_bytes"]})
        timing.append({"name": m["name"], "plan_time_us_median": m["plan_time_us_median"], "plan_time_us_max": m["plan_time_us_max"]})
    out = run([os.path.join(build, "bin", "eta_bench_milp")])
    memory = out[out.find("== Memory"):out.find("== 200 random")].strip().split("\n")[1:]
    rnd = out[out.find("== 200 random"):out.find("== Shared instances")]
    random_milps, random_timing = {}, {}
    for key in ("nodes", "pivots"):
        m = re.search(r"^eta %s\s+(\d+)\s+(\d+)\s+(\d+)" % key, rnd, re.M)
        random_milps[key] = [int(m.group(i)) for i in (1, 2, 3)]
    for key, pat in (("float_double", r"float agrees with double on (\d+) of (\d+)"),
                     ("cbc", r"eta and CBC agree on (\d+) of (\d+)")):
        m = re.search(pat, rnd)
        random_milps[key] = [int(m.group(1)), int(m.group(2))] if m else None
    m = re.search(r"^status \(double, MCU node pool\): (.*)$", rnd, re.M)
    random_milps["status"] = m.group(1).strip()
    for key, pat in (("eta_float_us", r"^eta float \(MCU capacity\)"), ("eta_double_us", r"^eta double"),
                     ("cbc_us", r"^CBC \(C API, same process\)")):
        m = re.search(pat + r"\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)", rnd, re.M)
        random_timing[key] = [float(m.group(i)) for i in (1, 2, 3)] if m else None
    instances, inst_timing = [], []
    section = out[out.find("== Shared instances"):]
    for m in re.finditer(r"^(\w+)\s+(\w+)\s+(\S+)\s+(\d+)\s+(\d+)\s+([\d.]+)$", section, re.M):
        instances.append({"instance": m.group(1), "status": m.group(2), "objective": m.group(3), "nodes": int(m.group(4)),
                          "pivots": int(m.group(5))})
        inst_timing.append({"instance": m.group(1), "time_ms": float(m.group(6))})
    if not instances:
        sys.exit("results: no shared-instance table in eta_bench_milp's output")
    helps = {tool: run([os.path.join(build, "bin", tool), "--help"]) for tool in TOOLS}
    digest = run([os.path.join(build, "bin", "eta_digest")]).strip().split("\n")
    return {"measured": {"paper": {"trace_hash": d["trace_hash"], "methods": methods}, "instances": instances, "help": helps,
                         "solver_memory": memory, "random_milps": random_milps,
                         "digest": {"value": digest[-1].split()[-1], "lines": len(digest)}},
            "timing": {"paper": timing, "instances": inst_timing, "random_milps": random_timing}}


def bench(build, out):
    """eta_bench's host timings (wall clock, not checked); its scaling plot goes to docs/scaling.svg."""
    tmp = os.path.join(build, "results_bench.json")
    run([os.path.join(build, "bin", "eta_bench"), "--json", tmp, "--scaling-svg", os.path.join(ROOT, "docs", "scaling.svg")])
    with open(tmp) as f:
        write(out, {"timing": json.load(f)})


# The solver's opt-in stages on the MIPLIB 3 instances (eta_milp flags), as docs/solver.md shows them.
STAGES = [("defaults", []), ("diving", ["--dive-period", "10"]), ("reliability branching", ["--reliability", "4"]),
          ("propagation + propagating dives", ["--propagate", "--dive-period", "10"]),
          ("propagation + dives + probing", ["--propagate", "--dive-period", "10", "--probing", "3"])]


def solver_stages(build):
    """eta_milp on every MIPLIB 3 instance of tests/data/public under each stage mix (deterministic;
    about 15 minutes, so `make results` measures it and ctest does not)."""
    files = sorted(glob.glob(os.path.join(ROOT, "tests", "data", "public", "miplib3", "*.mps")))
    rows = []
    for path in files:
        row = {"instance": os.path.splitext(os.path.basename(path))[0], "runs": []}
        for _, flags in STAGES:
            out = run([os.path.join(build, "bin", "eta_milp"), path] + flags)
            m = re.search(r"status (\w+) objective (\S+) bound (\S+) nodes (\d+)", out)
            row["runs"].append({"status": m.group(1), "objective": m.group(2), "bound": m.group(3), "nodes": int(m.group(4))})
        rows.append(row)
        print("results: stages %s done" % row["instance"], file=sys.stderr)
    return {"measured": {"stages": [name for name, _ in STAGES], "flags": [" ".join(f) for _, f in STAGES], "instances": rows}}


def capacity_quality(sim, seeds=20, periods=20):
    """Target assignment on quality.py's scenarios, once per capacity rung."""
    import quality
    tmp = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(sim))), "results_capacity.json")
    rows = {}
    for name, _, flag in RUNGS:
        t = {"covered": 0, "known": 0, "objective": 0, "shrinks": 0, "violations": 0}
        for seed in range(1, seeds + 1):
            r, _, _ = quality.run(sim, "random:%d" % seed, "intdirtgt", periods, 1, tmp, extra=["--capacity", flag])
            t["covered"] += sum(r["covered"])
            t["known"] += sum(r["known"])
            t["objective"] += sum(r["objective"])
            t["shrinks"] += r["shrinks"]
            t["violations"] += r["violations"]
        rows[name] = t
        print("results: capacity %s done" % name, file=sys.stderr)
    return {"measured": {"seeds": seeds, "periods": periods, "rungs": rows}}


# ---- rendering: one function per block name, from the loaded JSON files -----------------------

def load(name):
    path = os.path.join(RESULTS, name + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def num(v):
    return "{:,}".format(v)


def mega(v):
    return "%.1f M" % (v / 1e6)


def block_key_figures(r):
    m4 = r["cortex-m4f"]["measured"]
    d = m4["rungs"]["DefaultConfig"]
    host = r["host-timing"]
    lines = ["| figure (Planner<DefaultConfig>, the paper's scenario) | value |", "|---|---|",
             "| planner memory, `sizeof(Planner<DefaultConfig>)` on the M4 | %s B |" % num(d["replay"]["sizeof_planner"]),
             "| M4 production image (examples/minimal_firmware): text / data / bss | %s / %s / %s B |"
             % (num(d["image"]["text"]), num(d["image"]["data"]), num(d["image"]["bss"])),
             "| worst-case stack of a planner phase on the M4, with the solver's position search (a bound) | %s B |"
             % num(m4["stack"]["planner_with_search_bound"]),
             "| instructions per planning call on the emulated M4: median / max | %s / %s |"
             % (mega(d["replay"]["instructions_median"]), mega(d["replay"]["instructions_max"])),
             "| the same at 168 MHz, one instruction per cycle: median / max | %.0f / %.0f ms |"
             % (d["replay"]["instructions_median"] / 168e3, d["replay"]["instructions_max"] / 168e3),
             "| frames sent per robot and period / bytes | %.2f / %d |"
             % (d["replay"]["frames_per_robot_period"], d["replay"]["bytes_per_robot_period"])]
    if host:
        lines.append("| host planning time per robot and period (median, one core of the machine that ran `make results`) | %.0f us |"
                     % host["timing"]["eta_plan_us_median"])
    return lines


def block_footprint(r):
    lines = ["| target | configuration | sizeof(Planner) | image text | data | bss | instructions per planning call: median | p90 | max |",
             "|---|---|---|---|---|---|---|---|---|"]
    for preset, (_, label) in MCUS.items():
        if r.get(preset) is None:
            continue
        for name, _, _ in RUNGS:
            g = r[preset]["measured"]["rungs"][name]
            lines.append("| %s | %s | %s B | %s B | %s B | %s B | %s | %s | %s |" % (
                label, name, num(g["replay"]["sizeof_planner"]), num(g["image"]["text"]), num(g["image"]["data"]),
                num(g["image"]["bss"]), num(g["replay"]["instructions_median"]), num(g["replay"]["instructions_p90"]),
                num(g["replay"]["instructions_max"])))
    lines.append("")
    lines.append("| target | new ground (`new_ground_settings()`): sizeof(Planner<NewGroundConfig>) | instructions per planning "
                 "call: median | p90 | max | the same with 500 pivots and 1,000 scorings per period: median / max | outputs "
                 "bit-identical to the host |")
    lines.append("|---|---|---|---|---|---|---|")
    for preset, (_, label) in MCUS.items():
        if r.get(preset) is None or "new_ground" not in r[preset]["measured"]:
            continue
        g = r[preset]["measured"]["new_ground"]["replay"]
        small = [b for b in g["budgets"] if b["pivots"] == 500]
        lines.append("| %s | %s B | %s | %s | %s | %s | %d of %d |" % (
            label, num(g["sizeof_planner"]), num(g["instructions_median"]), num(g["instructions_p90"]),
            num(g["instructions_max"]),
            "%s / %s" % (num(small[0]["instructions_median"]), num(small[0]["instructions_max"])) if small else "-",
            g["bit_identical"], g["calls"]))
    lines.append("")
    lines.append("| target | worst-case stack: deepest planner phase (call graph) | milp::solve (float) | milp::solve down to "
                 "its heuristic call | position search (called through a pointer) | a planner phase with the position search (bound) |")
    lines.append("|---|---|---|---|---|---|")
    for preset, (_, label) in MCUS.items():
        if r.get(preset) is not None:
            s = r[preset]["measured"]["stack"]
            lines.append("| %s | %s B | %s B | %s B | %s B | %s B |" % (label, num(s["planner_phase_max"]), num(s["solve_float"]),
                                                                 num(s["solve_to_heuristic_float"]), num(s["position_search_float"]),
                                                                 num(s["planner_with_search_bound"])))
    return lines


def local_problem(suffix):
    """A rung's local problem "k, targets, explored", as its recording (benchmarks/mcu) says."""
    with open(os.path.join(ROOT, "benchmarks", "mcu", "paper_calls%s.inc" % suffix)) as f:
        text = f.read()
    return ", ".join(re.search(r"constexpr unsigned %s = (\d+);" % key, text).group(1)
                     for key in ("kNeighbours", "kLocalTargets", "kLocalExplored"))


def block_capacity(r):
    m4 = r["cortex-m4f"]["measured"]
    q = r["capacity-quality"]["measured"]
    base = q["rungs"]["DefaultConfig"]
    lines = ["| configuration | local problem (k, targets, explored) | sizeof(Planner) on the M4 | image text | static RAM (data + bss) | "
             "stack bound | M4 instructions per planning call: median / max | covered (%d scenarios x %d periods) | of DefaultConfig's | "
             "known | team objective of DefaultConfig's | local MILPs shrunk to fit |" % (q["seeds"], q["periods"]),
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, suffix, _ in RUNGS:
        g = m4["rungs"][name]
        t = q["rungs"][name]
        lines.append("| %s | %s | %s B | %s B | %s B | %s B | %s / %s | %d | %.2f | %d | %.3f | %d |" % (
            name, local_problem(suffix), num(g["replay"]["sizeof_planner"]), num(g["image"]["text"]),
            num(g["image"]["data"] + g["image"]["bss"]), num(m4["stack"]["planner_with_search_bound"]),
            mega(g["replay"]["instructions_median"]), mega(g["replay"]["instructions_max"]), t["covered"],
            t["covered"] / base["covered"] if base["covered"] else 0, t["known"],
            t["objective"] / base["objective"] if base["objective"] else 0, t["shrinks"]))
    return lines


def block_budget(r):
    d = r["cortex-m4f"]["measured"]["rungs"]["DefaultConfig"]["replay"]
    lines = ["| budget per period (pivots / scorings) | M4 instructions per planning call: median | max | most pivots in a period | "
             "most scorings in a period | answers out of reach | answers equal to the unbounded run |", "|---|---|---|---|---|---|---|",
             "| none | %s | %s | %s | %s | 0 | %d of %d |" % (num(d["instructions_median"]), num(d["instructions_max"]),
                                                         num(d["pivots_max"]), num(d["scorings_max"]), d["calls"], d["calls"])]
    for b in d["budgets"]:
        lines.append("| %s / %s | %s | %s | %s | %s | %d | %d of %d |" % (
            num(b["pivots"]), num(b["scorings"]), num(b["instructions_median"]), num(b["instructions_max"]), num(b["pivots_max"]),
            num(b["scorings_max"]), b["out_of_reach"], b["same_as_unbounded"], d["calls"]))
    return lines


def block_paper_run(r):
    h = r["host"]
    t = {x["name"]: x for x in h["timing"]["paper"]}
    lines = ["| method (paper scenario, 5 periods) | covered per period | known per period | conflicts | violations | "
             "frames per robot-period | largest frame | planning time median (host; ETA per robot, CGO per period) | trace hash |", "|---|---|---|---|---|---|---|---|---|"]
    for m in h["measured"]["paper"]["methods"]:
        lines.append("| %s | %s | %s | %d | %d | %.2f | %d B | %.0f us | `%s` |" % (
            m["name"], " ".join(str(x) for x in m["covered"]), " ".join(str(x) for x in m["known"]), m["conflicts"], m["violations"],
            m["frames_per_robot_period"], m["max_frame_bytes"], t[m["name"]]["plan_time_us_median"], m["trace_hash"]))
    lines.append("")
    lines.append("Trace hash of the whole run (`eta_sim --scenario paper --steps 5`): `%s`." % h["measured"]["paper"]["trace_hash"])
    return lines


def block_solver_instances(r):
    h = r["host"]
    t = {x["instance"]: x for x in h["timing"]["instances"]}
    lines = ["| instance | status | objective | nodes | pivots | time (host) |", "|---|---|---|---|---|---|"]
    for i in h["measured"]["instances"]:
        lines.append("| %s | %s | %s | %s | %s | %.1f ms |" % (i["instance"], i["status"], i["objective"], num(i["nodes"]),
                                                          num(i["pivots"]), t[i["instance"]]["time_ms"]))
    return lines


def block_solver_memory(r):
    lines = ["```"] + r["host"]["measured"]["solver_memory"] + ["```"]
    return lines


def block_solver_random(r):
    m = r["host"]["measured"]["random_milps"]
    t = r["host"]["timing"]["random_milps"]
    lines = ["| 200 random local-shaped MILPs | median | p90 | max |", "|---|---|---|---|",
             "| eta nodes | %d | %d | %d |" % tuple(m["nodes"]), "| eta pivots | %d | %d | %d |" % tuple(m["pivots"])]
    for key, label in (("eta_float_us", "eta, float, MCU capacity (host time)"), ("eta_double_us", "eta, double (host time)"),
                       ("cbc_us", "CBC through its C API, same process (host time)")):
        if t.get(key):
            lines.append("| %s | %.1f us | %.1f us | %.1f us |" % ((label,) + tuple(t[key])))
    lines.append("")
    lines.append("Statuses (double): %s. Float agrees with double on %d of %d." % (m["status"], m["float_double"][0], m["float_double"][1]) +
                 (" eta and CBC agree (status and optimum) on %d of %d." % tuple(m["cbc"]) if m.get("cbc") else ""))
    return lines


def block_solver_stages(r):
    st = r["solver-stages"]["measured"]
    lines = ["| instance | " + " | ".join("%s (`%s`)" % (n, f) if f else n for n, f in zip(st["stages"], st["flags"])) + " |",
             "|---|" + "---|" * len(st["stages"])]
    short = {"optimal": "optimal", "node_limit_feasible": "node limit", "node_limit_no_incumbent": "node limit, none",
             "iteration_limit_feasible": "pivot limit", "iteration_limit_no_incumbent": "pivot limit, none"}
    for row in st["instances"]:
        cells = []
        for x in row["runs"]:
            what = short.get(x["status"], x["status"])
            cells.append("%s, %s nodes" % (what, num(x["nodes"])) + ("" if x["status"] == "optimal" else ", incumbent %s" % x["objective"]))
        lines.append("| %s | %s |" % (row["instance"], " | ".join(cells)))
    return lines


def block_determinism(r):
    d = r["host"]["measured"]["digest"]
    return ["The determinism digest of this version (`eta_digest`, %d lines): `%s`. `make test-determinism` requires "
            "the same %d lines, bit for bit, from `eta_mcu_digest` on the emulated M4, M7 and RV32." % (d["lines"], d["value"], d["lines"])]


def block_host_timing(r):
    b = r["host-timing"]["timing"]
    lines = ["| team size (generated scenarios, constant density) | ETA planning time per robot, median | frames per robot-period | "
             "CGO per period |", "|---|---|---|---|"]
    for s in b["scaling"]:
        lines.append("| %d | %s us | %s | %s |" % (s["robots"], "%.0f" % s["eta_plan_us_median"] if s["eta_plan_us_median"] else "-",
                                                  "%.2f" % s["frames_per_robot_period"] if s["frames_per_robot_period"] else "-",
                                                  "%.0f us" % s["cgo_us"] if s["cgo_us"] else "-"))
    lines.append("")
    lines.append("Paper scenario: ETA planning per robot median %.0f us, p90 %.0f us, max %.0f us; CGO per period median %.0f us "
                 "(%.0f x the ETA robot's median)." % (b["eta_plan_us_median"], b["eta_plan_us_p90"], b["eta_plan_us_max"],
                                                       b["cgo_us_median"], b["cgo_over_eta"]))
    return lines


def block_quality(r):
    import quality
    return quality.tables(r["quality"])


def block_loss_sweep(r):
    import loss_sweep
    return loss_sweep.tables(r["loss-sweep"])


def block_stress(r):
    import stress
    return stress.tables(r["stress"])


def block_tuning_pairs(r):
    import tuning_pairs
    return tuning_pairs.tables(r["tuning-pairs"])


def block_firmware_example(r):
    """examples/minimal_firmware/main.cpp from its first #include: the README's firmware example."""
    with open(os.path.join(ROOT, "examples", "minimal_firmware", "main.cpp")) as f:
        code = f.read()
    return ["```cpp"] + code[code.index("#include"):].rstrip("\n").split("\n") + ["```"]


BLOCKS = {"firmware-example": block_firmware_example, "key-figures": block_key_figures, "footprint": block_footprint, "capacity": block_capacity, "budget": block_budget,
          "paper-run": block_paper_run, "solver-instances": block_solver_instances,
          "solver-memory": block_solver_memory, "solver-stages": block_solver_stages, "determinism": block_determinism, "solver-random": block_solver_random, "host-timing": block_host_timing,
          "quality": block_quality, "loss-sweep": block_loss_sweep, "stress": block_stress,
          "tuning-pairs": block_tuning_pairs}
BLOCK_RE = re.compile(r"(<!-- results:([\w-]+) -->\n)(.*?)(<!-- /results:\2 -->)", re.S)


def block_help(r, tool):
    """A tool's --help, as this version prints it."""
    return ["```"] + r["host"]["measured"]["help"][tool].rstrip("\n").split("\n") + ["```"]


def render_page(text, r):
    def repl(m):
        name = m.group(2)
        if name.startswith("help-") and name[5:] in TOOLS:
            make = lambda res: block_help(res, name[5:])
        elif name in BLOCKS:
            make = BLOCKS[name]
        else:
            sys.exit("results: unknown block '%s'" % name)
        try:
            body = "\n".join(make(r)) + "\n"
        except (KeyError, TypeError) as e:
            sys.exit("results: block '%s' needs a figure docs/results/ does not have (%s): run `make results`" % (name, e))
        return m.group(1) + body + m.group(4)
    return BLOCK_RE.sub(repl, text)


def all_results():
    names = list(MCUS) + ["host", "host-timing", "quality", "capacity-quality", "loss-sweep", "stress", "solver-stages",
                          "tuning-pairs"]
    return {n: load(n) for n in names}


def render(check, pages=None):
    r = all_results()
    bad = 0
    pages = pages or PAGES
    for page in pages:
        with open(page) as f:
            text = f.read()
        new = render_page(text, r)
        if new == text:
            continue
        rel = os.path.relpath(page, ROOT)
        if check:
            bad += 1
            sys.stdout.writelines(difflib.unified_diff(text.splitlines(True), new.splitlines(True), rel + " (committed)",
                                                       rel + " (from docs/results)"))
        else:
            with open(page, "w") as f:
                f.write(new)
            print("results: wrote %s" % rel)
    if bad:
        print("results: %d page(s) differ from docs/results/*.json: a generated figure was edited by hand or the JSON "
              "changed without `python3 scripts/results.py render`" % bad)
        return 1
    if check:
        print("results: every generated block of %d pages matches docs/results" % len(pages))
    return 0


def differences(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            out += differences(a.get(k), b.get(k), path + "." + str(k))
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, "%s[%d]" % (path, i))
        return out
    return [] if a == b else ["%s: documented %s, this build %s" % (path, json.dumps(a), json.dumps(b))]


def check_build(preset, build):
    now = measure_host(build) if preset == "host" else measure_mcu(preset, build)
    committed = load(preset)
    if committed is None:
        print("results: docs/results/%s.json is missing: run `make results`" % preset)
        return 1
    diff = differences(committed["measured"], now["measured"])
    for d in diff:
        print(d)
    if diff:
        print("results: %d figure(s) of docs/results/%s.json differ from what this build measures: run `make results` "
              "and commit the JSON and the pages" % (len(diff), preset))
        return 1
    print("results: every deterministic figure of docs/results/%s.json matches this build" % preset)
    return 0


def write(path, data):
    with open(path, "w") as f:
        json.dump(data, f, indent=1, sort_keys=True)
        f.write("\n")


def main(argv):
    if len(argv) >= 4 and argv[0] == "measure-mcu":
        write(argv[3], measure_mcu(argv[1], argv[2]))
    elif len(argv) >= 3 and argv[0] == "measure-host":
        write(argv[2], measure_host(argv[1]))
    elif len(argv) >= 3 and argv[0] == "solver-stages":
        write(argv[2], solver_stages(argv[1]))
    elif len(argv) >= 3 and argv[0] == "bench":
        bench(argv[1], argv[2])
    elif len(argv) >= 3 and argv[0] == "capacity-quality":
        write(argv[2], capacity_quality(argv[1]))
    elif argv and argv[0] == "render":
        return render("--check" in argv[1:], [os.path.abspath(a) for a in argv[1:] if a != "--check"])
    elif len(argv) >= 3 and argv[0] == "check-build":
        return check_build(argv[1], argv[2])
    else:
        sys.exit(__doc__)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
