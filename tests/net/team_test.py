#!/usr/bin/env python3
"""Runs the paper's scenario as one eta_node process per robot through eta_team and checks:
eta_team succeeds, the allocation equals eta_sim's with the same loss and seed (--check-sim),
every node exited cleanly, and no process it started is left. With --lockstep the launcher
releases each phase (the verdict does not depend on the machine's load); without it the team
runs in real time, and a run with period deadline misses is reported as that outcome (the
allocation is then not compared) instead of as a mismatch. With --occupy J, robot J's UDP port is
taken first: then eta_team must fail, say why, and still stop every node it started. With
--node STUCK, the nodes never finish: eta_team must stop them all after its timeout.

As root, the whole check runs inside a private network namespace that has only `lo` (no
packet can leave the machine whatever the middleware does); otherwise on the host's loopback
with the loopback-only configuration of the ports."""
import argparse
import os
import shutil
import socket
import subprocess
import sys
import time


def can_unshare():
    if os.geteuid() != 0 or shutil.which("unshare") is None or shutil.which("ip") is None:
        return False
    return subprocess.run(["unshare", "-n", "true"], capture_output=True).returncode == 0


def leftovers(marker):
    """Processes with an argument that is marker (the run's own log folder) or a path inside it.
    Whole arguments, not substrings: tests run side by side, and one's folder name may begin
    with another's (udp, udp_loss, udp_loss_auth)."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                args = [x.decode(errors="replace") for x in f.read().split(b"\0") if x]
        except OSError:
            continue
        if any(x == marker or x.startswith(marker + "/") for x in args) and not any("team_test.py" in x for x in args):
            found.append(f"{pid}: {' '.join(args)}")
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("eta_team")
    ap.add_argument("--port", required=True, choices=["udp", "dds"])
    ap.add_argument("--period-ms", type=int, default=900)
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--method", default="intdirtgt")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--udp-base", type=int, default=47400)
    ap.add_argument("--dds-domain", type=int, default=7)
    ap.add_argument("--logs", required=True)
    ap.add_argument("--occupy", type=int, default=-1, help="take robot J's UDP port first (failure path)")
    ap.add_argument("--node", help="a stand-in for eta_node that never finishes (timeout path)")
    ap.add_argument("--lockstep", action="store_true", help="phases released by eta_team, not the clock")
    ap.add_argument("--loss", action="append", default=[], help="link model(s) on the received frames")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--auth", action="store_true", help="authenticated frames")
    ap.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()

    if not a.inside and can_unshare():
        cmd = [sys.executable, os.path.abspath(__file__), "--inside"] + sys.argv[1:]
        r = subprocess.run(["unshare", "-n", "sh", "-c", 'ip link set lo up && exec "$@"', "sh"] + cmd)
        return r.returncode
    print("fence:", "private network namespace (only lo)" if a.inside else "loopback-only port configuration (not root: no namespace)")

    os.makedirs(a.logs, exist_ok=True)
    marker = os.path.abspath(a.logs)
    blocker = None
    if a.occupy >= 0:
        blocker = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        blocker.bind(("127.0.0.1", a.udp_base + a.occupy))
    cmd = [a.eta_team, "--port", a.port, "--method", a.method, "--steps", str(a.steps), "--rounds", str(a.rounds), "--period-ms", str(a.period_ms),
           "--udp-base", str(a.udp_base), "--dds-domain", str(a.dds_domain), "--logs", marker, "--check-sim"]
    if a.lockstep:
        cmd += ["--lockstep"]
    for l in a.loss:
        cmd += ["--loss", l]
    cmd += ["--seed", str(a.seed)] + (["--auth"] if a.auth else [])
    if a.node:
        cmd += ["--node", a.node, "--timeout-s", "2"]
    print("$", " ".join(cmd), flush=True)
    limit = a.steps * a.period_ms / 1000.0 + 240
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = p.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, 9)
        out, err = p.communicate()
        print(out, err)
        print(f"FAIL: eta_team still running after {limit:.0f} s")
        return 1
    elapsed = time.monotonic() - t0
    print(out)
    print(err)
    print(f"eta_team took {elapsed:.1f} s, exit code {p.returncode}")
    failures = []
    left = leftovers(marker)
    if left:
        failures.append("processes left running:\n  " + "\n  ".join(left))
        for line in left:
            try:
                os.kill(int(line.split(":")[0]), 9)
            except OSError:
                pass
    if a.node:
        if p.returncode == 0:
            failures.append("eta_team succeeded although no node finished")
        if ("no word from node(s)" if a.lockstep else "still running 2 s after the last period") not in err:
            failures.append("eta_team did not say that the nodes overran")
        if "0 exited cleanly, 8 stopped by eta_team" not in err:
            failures.append("eta_team did not stop all 8 nodes")
    elif a.occupy >= 0:
        if p.returncode == 0:
            failures.append("eta_team succeeded although a node could not bind its port")
        if "exited before it was ready" not in err:
            failures.append("eta_team did not say which node failed")
        if "cannot bind 127.0.0.1:%d" % (a.udp_base + a.occupy) not in open(os.path.join(marker, "node%d.err" % a.occupy)).read():
            failures.append("the failing node did not say why")
    else:
        realtime_busy = not a.lockstep and p.returncode == 4 and "not compared:" in out and "deadline misses" in out
        if realtime_busy:
            print("OUTCOME: real time missed period deadlines on this machine (reported, allocation not compared)")
        elif p.returncode != 0:
            failures.append(f"eta_team exited with {p.returncode}")
        if not realtime_busy and ") : identical" not in out.replace("): identical", ") : identical"):
            failures.append("the team's allocation is not eta_sim's")
        if "exited cleanly, 0 stopped by eta_team" not in err:
            failures.append("not every node exited cleanly by itself")
        if "Table II" not in out:
            failures.append("no Table II")
    if blocker is not None:
        blocker.close()
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
