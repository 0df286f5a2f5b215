#!/usr/bin/env python3
"""The firmware-in-the-loop team (eta_team --port m4), end to end.

usage: check_fil.py ETA_TEAM M4_BUILD MODE [ARGS...]
  match ARGS...           the paper team with ARGS and --check-sim: exit 0, "identical", every image's
                          stack high-water mark inside its stack region, no malformed packet
  full ARGS...            as match, on a world (ARGS' --scenario) that fills the images' target
                          store: the JSON counts targets replaced or dropped (the store's policy)
  fault REGEX ARGS...     a run that must fail: exit 1, the error matching REGEX (it names the robot)
  sigterm ARGS...         SIGTERM to eta_team while the images plan: exit 1 "interrupted"
Every mode then requires that no qemu-system-arm process of the run is left (none holds a file of
the run's log folder open, which every image of it does while it runs).
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def qemu_of(log_dir):
    """PIDs of qemu processes with a file under log_dir open."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                if b"qemu-system-arm" not in f.read():
                    continue
            for fd in os.listdir(f"/proc/{pid}/fd"):
                if os.readlink(f"/proc/{pid}/fd/{fd}").startswith(log_dir):
                    found.append(int(pid))
                    break
        except OSError:
            continue
    return found


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    team, build, mode = sys.argv[1], sys.argv[2], sys.argv[3]
    rest = sys.argv[4:]
    regex = None
    if mode == "fault":
        regex, rest = rest[0], rest[1:]
    log_dir = tempfile.mkdtemp(prefix="eta_fil_")
    cmd = [team, "--port", "m4", "--m4-build", build, "--logs", log_dir] + rest
    json_file = os.path.join(log_dir, "team.json")
    if mode in ("match", "full"):
        cmd.append("--check-sim")
    if mode == "full":
        cmd += ["--json", json_file]
    print("$", " ".join(cmd), flush=True)
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if mode == "sigterm":
        time.sleep(3)
        running = qemu_of(log_dir)
        print(f"{len(running)} images running after 3 s; SIGTERM to eta_team")
        if not running:
            print("FAIL: no image was running when the signal was sent")
            proc.kill()
            return 1
        proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=600)
    wall = time.monotonic() - t0
    print(out)
    print(err, file=sys.stderr)
    print(f"exit {proc.returncode}, wall {wall:.1f} s")
    ok = True
    left = qemu_of(log_dir)
    if left:
        print(f"FAIL: qemu processes left behind: {left}")
        for pid in left:
            os.kill(pid, signal.SIGKILL)
        ok = False
    if mode == "full":
        import json
        try:
            with open(json_file) as f:
                o = json.load(f)["methods"][0]["overflow"]
            print(f"images' overflow counts: {o}")
            if o["targets_replaced"] + o["targets_dropped"] == 0:
                print("FAIL: the target store never filled")
                ok = False
        except (OSError, KeyError, ValueError) as e:
            print(f"FAIL: no overflow counts in {json_file}: {e}")
            ok = False
    if mode in ("match", "full"):
        if proc.returncode != 0 or "identical" not in out:
            print("FAIL: not identical to eta_sim")
            ok = False
        stacks = re.findall(r"^\s*\d+\s+\d+\s+\d+\s+\d+\s+\d+\s+\d+\s+(\d+)/(\d+)$", out, re.M)
        if len(stacks) == 0 or any(int(u) >= int(of) for u, of in stacks):
            print(f"FAIL: stack high-water marks {stacks}")
            ok = False
        if "malformed packets at the images 0," not in out:
            print("FAIL: malformed packets on a line")
            ok = False
    elif mode == "fault":
        if proc.returncode != 1 or not re.search(regex, err):
            print(f"FAIL: expected exit 1 and /{regex}/ on stderr")
            ok = False
    elif mode == "sigterm":
        if proc.returncode != 1 or "interrupted" not in err:
            print("FAIL: expected exit 1, 'interrupted'")
            ok = False
    print("PASS" if ok else f"FAIL (the images' logs: {log_dir})")
    if ok:
        shutil.rmtree(log_dir, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
