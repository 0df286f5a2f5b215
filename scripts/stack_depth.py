#!/usr/bin/env python3
"""Worst-case stack depth from GCC's -fcallgraph-info=su output (.ci files, VCG format).

usage: stack_depth.py [--to CALLEE] ROOTS FILE.ci [FILE.ci ...]   (ROOTS: substrings separated by
       '|', or "library": the library's entry points, LIBRARY_ROOTS, as ctest and scripts/results.py
       use them)
Prints the deepest call chain below every function whose demangled label contains
ROOT_SUBSTRING, with the bytes of each frame. With --to, the deepest chain from each root down to
a function whose label contains CALLEE, that function's frame included (the stack in use when it
makes a call the graph cannot follow, such as one through a function pointer); a root that never
reaches it is printed as "0 bytes ... (does not reach CALLEE)". Exits 1 if the graph has a cycle (recursion makes
the depth unbounded) or a frame of dynamic size; calls to functions outside the given files
(compiler helpers, libc) count as 0 bytes and are listed.
"""
import re
import sys

# The entry points of eta_core whose stack is bounded (ctest eta.<mcu>.stack_depth_bounded) and
# published (docs/benchmarks.md).
LIBRARY_ROOTS = ("eta::milp::solve(|eta::model::rectilinear_distance(|eta::model::evaluate(|eta::model::validate(|"
                 "eta::model::add_explored(|eta::planner::PlannerCore::|eta::model::complete_lp_positions")
NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')


def key(title):
    return title.rsplit(":", 1)[-1] if ":" in title and "/" in title else title


def main(argv):
    callee = None
    if len(argv) >= 3 and argv[1] == "--to":
        callee, argv = argv[2], [argv[0]] + argv[3:]
    if len(argv) < 3:
        print(__doc__)
        return 2
    root_text, files = argv[1], argv[2:]
    if root_text == "library":
        root_text = LIBRARY_ROOTS
    size, label, dynamic, calls = {}, {}, set(), {}
    for path in files:
        text = open(path, encoding="utf-8", errors="replace").read()
        for title, lab in NODE.findall(text):
            k = key(title)
            m = re.search(r"\\n(\d+) bytes \(([^)]*)\)", lab)
            if m:
                size[k] = int(m.group(1))
                label[k] = lab.split("\\n")[0]
                if "dynamic" in m.group(2) and "bounded" not in m.group(2):
                    dynamic.add(k)
            else:
                label.setdefault(k, lab.split("\\n")[0])
        for src, dst in EDGE.findall(text):
            calls.setdefault(key(src), set()).add(key(dst))
    best, state, external, cycle = {}, {}, set(), []

    def depth(f, stack):
        if state.get(f) == 1:
            cycle.append(" -> ".join(label.get(g, g) for g in stack[stack.index(f):] + [f]))
            return 0, []
        if f in best:
            return best[f]
        if f not in size:
            external.add(label.get(f, f))
            return 0, []
        state[f] = 1
        deepest, chain = 0, []
        for g in sorted(calls.get(f, ())):
            d, c = depth(g, stack + [f])
            if d > deepest:
                deepest, chain = d, c
        state[f] = 2
        best[f] = (size[f] + deepest, [f] + chain)
        return best[f]

    reach = {}

    def depth_to(f, stack):
        """The deepest chain from f down to a function labelled with `callee` (None: none)."""
        if f in stack or f not in size:
            return None
        if f in reach:
            return reach[f]
        if callee in label.get(f, ""):
            reach[f] = (size[f], [f])
            return reach[f]
        deepest = None
        for g in sorted(calls.get(f, ())):
            d = depth_to(g, stack + [f])
            if d is not None and (deepest is None or d[0] > deepest[0]):
                deepest = d
        reach[f] = None if deepest is None else (size[f] + deepest[0], [f] + deepest[1])
        return reach[f]

    roots = [f for f in size if any(r in label.get(f, "") for r in root_text.split("|"))]
    if not roots:
        print("no function matches", root_text)
        return 2
    status = 0
    for r in sorted(roots, key=lambda f: label[f]):
        total, chain = depth(r, [])
        if callee is not None:
            found = depth_to(r, [])
            if found is None:
                print(f"0 bytes: {label[r]} (does not reach {callee})")
                continue
            total, chain = found
        print(f"{total} bytes: {label[r]}")
        for f in chain:
            print(f"  {size[f]:6d}  {label[f]}")
    if external:
        print("outside the analysed files (counted as 0):", ", ".join(sorted(external)))
    if cycle:
        print("RECURSION (unbounded stack):", *cycle, sep="\n  ")
        status = 1
    if dynamic:
        print("dynamic frames:", ", ".join(label[f] for f in sorted(dynamic)))
        status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
