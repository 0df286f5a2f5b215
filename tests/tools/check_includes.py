#!/usr/bin/env python3
"""Fails when a file under lib/ includes anything but lib/'s own headers, the C++ standard
library's freestanding-friendly headers it is allowed, and Eigen (the design card: nothing else
in lib/). Quoted includes must resolve inside lib/ (next to the file, or under lib/include);
angle includes must be a standard header from the list below or Eigen/..."""
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
LIB = os.path.realpath(os.path.join(ROOT, "lib"))
STANDARD = {
    "algorithm", "array", "cfloat", "climits", "cmath", "cstddef", "cstdint", "cstring", "initializer_list",
    "iterator", "limits", "new", "type_traits", "utility",
}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')

bad = []
files = 0
for dirpath, _, names in os.walk(LIB):
    for name in sorted(names):
        if not name.endswith((".hpp", ".cpp", ".h")):
            continue
        path = os.path.join(dirpath, name)
        files += 1
        with open(path, encoding="utf-8") as fh:
            for number, line in enumerate(fh, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                kind, header = m.groups()
                where = "%s:%d: #include %s%s%s" % (os.path.relpath(path, ROOT), number, kind, header, ">" if kind == "<" else '"')
                if kind == "<":
                    if header not in STANDARD and not header.startswith("Eigen/"):
                        bad.append(where + " (not an allowed standard header, not Eigen)")
                    continue
                candidates = [os.path.join(dirpath, header), os.path.join(LIB, "include", header)]
                found = [os.path.realpath(c) for c in candidates if os.path.isfile(c)]
                if not found:
                    bad.append(where + " (not found in lib/: outside lib/include)")
                elif not all(f.startswith(LIB + os.sep) for f in found):
                    bad.append(where + " (resolves outside lib/)")
for b in bad:
    print(b)
print("%d files under lib/, %d includes outside lib/include, the standard headers and Eigen" % (files, len(bad)))
sys.exit(1 if bad or files == 0 else 0)
