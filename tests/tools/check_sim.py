#!/usr/bin/env python3
"""End-to-end checks of eta_sim on the paper's scenario (issues 4 and 6).

usage: check_sim.py ETA_SIM ETA_MILP CBC_OR_EMPTY

1. Table II: `--scenario paper --method all --steps 5`: no invariant violation; Intentions +
   Directives + Target assignment and CGO cover every target they know at every step (the
   paper's rows for both); CGO has an incumbent for every group; the SVG pictures parse as XML and
   hold the expected elements.
2. Determinism: same seed, same trace hash; another seed under loss, another hash.
3. Zero invariant violations with 50% Bernoulli loss, Gilbert-Elliott bursts and all links cut.
4. Bad flags: exit code 2 and one line on stderr.
5. The exported MILPs of the paper's scenario: eta's solver (eta_milp) and CBC give the same
   optimum wherever both prove optimality; the presolve statistics are printed.
"""
import glob
import json
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

SIM, MILP, CBC = sys.argv[1], sys.argv[2], (sys.argv[3] if len(sys.argv) > 3 else "")
WORK = tempfile.mkdtemp(prefix="eta_check_sim_")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def sim(args, expect=0):
    p = subprocess.run([SIM] + args, capture_output=True, text=True)
    if p.returncode != expect:
        print(p.stdout, p.stderr)
    check(p.returncode == expect, "eta_sim %s exits %d" % (" ".join(args), expect))
    return p


def load(path):
    with open(path) as f:
        return json.load(f)


# 1. Table II on the paper's scenario, with pictures and the MILPs exported.
j = os.path.join(WORK, "paper.json")
svg = os.path.join(WORK, "svg")
exp = os.path.join(WORK, "milp")
p = sim(["--scenario", "paper", "--method", "all", "--steps", "5", "--json", j, "--svg", svg, "--export-milp", exp, "--quiet"])
print(p.stdout)
check("Table II" in p.stdout, "Table II is printed")
d = load(j)
methods = {m["name"]: m for m in d["methods"]}
check(set(methods) == {"int", "dir", "intdir", "intdirtgt", "cgo"}, "all five methods ran")
for name, m in methods.items():
    check(m["violations"] == 0, "%s: zero invariant violations" % name)
    check(len(m["covered"]) == 5 and len(m["known"]) == 5, "%s: five steps" % name)
# The paper's Table II: with target assignment, and centrally, every known target is covered.
# (Which targets become known depends on each method's own moves: ETA and CGO are compared on
# coverage in docs/benchmarks.md, over many scenarios, not asserted step by step on one.)
for name in ("intdirtgt", "cgo"):
    cov, known = methods[name]["covered"], methods[name]["known"]
    check(cov == known, "%s covers every target it knows at every step (%s of %s)" % (name, cov, known))
# With the new-ground E (--preset new-ground) target assignment also covers all it knows; the
# robots go where nobody has been, so a CGO move may be cut short by an obstacle nobody knew:
# CGO then misses at most one known target per move cut short.
jn = os.path.join(WORK, "new_ground.json")
sim(["--scenario", "paper", "--method", "intdirtgt,cgo", "--steps", "5", "--preset", "new-ground", "--json", jn, "--quiet"])
ng = {m["name"]: m for m in load(jn)["methods"]}
check(ng["intdirtgt"]["covered"] == ng["intdirtgt"]["known"],
      "new ground: intdirtgt covers every target it knows at every step (%s of %s)" % (ng["intdirtgt"]["covered"], ng["intdirtgt"]["known"]))
check(sum(ng["cgo"]["known"]) - sum(ng["cgo"]["covered"]) <= ng["cgo"]["blocked"],
      "new ground: cgo covers every target it knows but where a move was cut short (%s of %s, %d cut short)"
      % (ng["cgo"]["covered"], ng["cgo"]["known"], ng["cgo"]["blocked"]))
groups = methods["cgo"]["solves"]
check(len(groups) >= 5 and all(g["status"] in ("optimal", "gap_limit", "node_limit_feasible") for g in groups),
      "CGO has an incumbent for every group (%s)" % sorted(set(g["status"] for g in groups)))
print("CGO gaps per group: %s" % [g["gap"] for g in groups])
for name in ("int", "dir", "intdir", "intdirtgt"):
    check(methods[name]["max_frame_bytes"] <= 32, "%s: frames fit the 32-byte MTU" % name)
totals = {n: sum(methods[n]["covered"]) for n in methods}
print("targets covered over the five steps:", totals)
files = sorted(glob.glob(os.path.join(svg, "*.svg")))
check(len(files) == 25, "one SVG per step and method (%d)" % len(files))
ns = "{http://www.w3.org/2000/svg}"
for f in files:
    root = ET.parse(f).getroot()
    by_class = {}
    for e in root.iter():
        c = e.get("class")
        if c:
            by_class[c] = by_class.get(c, 0) + 1
    ok = (root.tag == ns + "svg" and by_class.get("robot") == 8 and by_class.get("sensing") == 8 and
          by_class.get("comm") == 8 and by_class.get("obstacle") == 3 and by_class.get("target", 0) >= 4 and
          root.find(".//%srect[@id='environment']" % ns) is not None)
    if not ok:
        check(False, "%s has the environment, 3 obstacles, 8 robots with their circles, targets: %s" % (os.path.basename(f), by_class))
check(True, "every SVG parses as XML with the expected elements")
with open(os.path.join(svg, "index.html")) as f:
    html = f.read()
m = re.search(r'<script type="application/json" id="run-data">(.*?)</script>', html, re.S)
page = json.loads(m.group(1)) if m else {"methods": []}
check(sorted(x["name"] for x in page["methods"]) == sorted(methods) and all(len(x["steps"]) == 5 for x in page["methods"]),
      "index.html, the run viewer, holds every method's five steps (its browser test: eta.view.*)")

# 2. Determinism.
def hash_of(args):
    out = os.path.join(WORK, "h.json")
    sim(["--method", "intdirtgt", "--steps", "3", "--quiet", "--json", out] + args)
    return load(out)["trace_hash"]


a = hash_of(["--seed", "5", "--loss", "bernoulli:0.3"])
b = hash_of(["--seed", "5", "--loss", "bernoulli:0.3"])
c = hash_of(["--seed", "6", "--loss", "bernoulli:0.3"])
check(a == b, "same seed, same trace hash (%s)" % a)
check(a != c, "another seed under loss, another trace hash (%s, %s)" % (a, c))

# 3. Invariants under loss.
for loss in (["--loss", "bernoulli:0.5"], ["--loss", "burst:0.1,0.3"], ["--loss", "bernoulli:1"],
             ["--loss", "partition:1-5", "--loss", "dup:0.2", "--loss", "corrupt:0.2", "--loss", "delay:0.2"]):
    out = os.path.join(WORK, "l.json")
    sim(["--method", "all", "--steps", "3", "--quiet", "--json", out] + loss)
    dd = load(out)
    check(all(m["violations"] == 0 for m in dd["methods"]), "zero violations with %s" % " ".join(loss))
    if loss[1] == "bernoulli:1":
        check(all(ls["delivered"] == 0 for ls in dd["link_stats"]), "all links cut: nothing delivered")

# 4. Bad flags.
for args, pattern in ((["--frobnicate"], "unknown option '--frobnicate'"), (["--steps", "x"], "--steps needs"),
                      (["--loss", "bernoulli:2"], "bad probability"), (["--method", "best"], "unknown method"),
                      (["--scenario", os.path.join(WORK, "none.scn")], "cannot open")):
    p = sim(args, expect=2)
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    check(len(lines) == 1 and pattern in lines[0], "%s: one-line error '%s'" % (" ".join(args), pattern))

# 5. The exported MILPs: eta's solver against CBC, and presolve statistics.
print("\npresolve statistics of the local problems (k = 4, paper scenario, step 1-5, Planner<DefaultConfig> capacity):")
print("%-10s %6s %6s %6s %6s %6s" % ("method", "robots", "naive", "binary", "rows", "cols"))
for name in ("int", "dir", "intdir", "intdirtgt", "cgo"):
    s = [x for x in methods[name]["solves"] if x.get("round", 0) == 0]  # plan()'s solves (ETA) / groups
    full = [x for x in s if x["robots"] == (5 if name != "cgo" else x["robots"]) and x["rows"] > 0]
    if full:
        avg = lambda k: sum(x[k] for x in full) / len(full)
        print("%-10s %6.1f %6.1f %6.1f %6.1f %6.1f" % (name, avg("robots"), avg("binaries_naive"), avg("binaries"), avg("rows"), avg("cols")))
# The cross-check needs MILPs that eta's generic branch and bound (no planner heuristic) proves:
# the same scenario with k = 1 (local problems of self + one neighbour). The full local problems
# (k = 4) of step 1 are tried too (most are too large to prove within the limit; they are
# counted, not compared).
small = os.path.join(WORK, "milp_k1")
k1 = os.path.join(WORK, "paper_k1.scn")
with open(os.path.join(ROOT, "sim_host", "scenarios", "paper.scn")) as fh:
    text = fh.read()
check(re.search(r"^k 4$", text, re.M) is not None, "paper.scn has 'k 4'")
with open(k1, "w") as fh:
    fh.write(re.sub(r"^k 4$", "k 1", text, flags=re.M))
sim(["--scenario", k1, "--method", "intdirtgt", "--steps", "5", "--export-milp", small, "--quiet"])
instances = [(f, 20000) for f in sorted(glob.glob(os.path.join(small, "*.mps")))]
instances += [(f, 2000) for f in sorted(glob.glob(os.path.join(exp, "step1_*.mps")))]
compared = agreed = 0
for f, limit in instances:
    e = subprocess.run([MILP, f, "--node-limit", str(limit)], capture_output=True, text=True)
    m = re.search(r"status (\S+) objective (\S+)", e.stdout)
    if not m or m.group(1) != "optimal":
        continue
    if not CBC:
        continue
    with open(f) as fh:
        maximise = "OBJSENSE" in fh.read(200)
    r = subprocess.run([CBC, f, "preprocess", "off"] + (["max"] if maximise else []) + ["sec", "60", "solve"],
                       capture_output=True, text=True)
    if "Optimal solution found" not in r.stdout:
        continue
    cbc_obj = float(re.search(r"Objective value:\s+(\S+)", r.stdout).group(1))
    eta_obj = float(m.group(2))
    compared += 1
    same = abs(eta_obj - cbc_obj) <= 1e-6 * max(1.0, abs(cbc_obj))
    agreed += 1 if same else 0
    if not same:
        check(False, "%s: eta %s, CBC %s" % (os.path.basename(f), eta_obj, cbc_obj))
print("exported MILPs: %d, proven optimal by both: %d, same optimum: %d" % (len(instances), compared, agreed))
if CBC:
    check(compared >= 20 and agreed == compared, "eta and CBC agree on every exported MILP both solve (%d of %d)" % (agreed, compared))

print("\n%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
