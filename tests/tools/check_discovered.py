#!/usr/bin/env python3
"""Every doctest case of a test binary must be a ctest test that runs it. A case whose name
CMake cannot carry (a ';' splits it into two list items) becomes tests that match no case and
pass without running anything: this check fails instead.
usage: check_discovered.py CTEST BUILD_DIR PREFIX BINARY..."""
import subprocess
import sys


def main():
    ctest, build, prefix, binaries = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    listed = subprocess.run([ctest, "--test-dir", build, "-N"], capture_output=True, text=True, check=True).stdout
    tests = set()
    for line in listed.splitlines():
        line = line.strip()
        if line.startswith("Test") and ": " in line:
            tests.add(line.split(": ", 1)[1])
    missing = []
    cases = 0
    for b in binaries:
        out = subprocess.run([b, "--list-test-cases", "--no-intro"], capture_output=True, text=True, check=True).stdout
        for name in out.splitlines():
            if not name or name.startswith("[doctest]") or name.startswith("="):
                continue
            cases += 1
            if prefix + name not in tests:
                missing.append(name)
    print(f"{cases} doctest cases, {len(tests)} ctest tests")
    for m in missing:
        print(f"FAIL: no ctest test runs '{m}' (a ';' in the name?)")
    return 1 if missing or cases == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
