#!/usr/bin/env python3
"""Nothing of a run is lost: eta_sim stopped early still writes its tables and JSON.

  check_partial.py ETA_SIM

- an eta assert (--inject-assert 3): stderr names the code and file:line, exit 4, the JSON holds
  steps 1-2 (the step it fired in is dropped), marked partial, later methods not run;
- --time-limit: exit 4 after the step under way, partial, reason time_limit;
- SIGTERM during a long run: exit 4, the finished steps in the JSON, reason signal;
- --trap-on-assert: the default handler traps (SIGILL), as on a robot.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile


def fail(what):
    sys.exit("FAIL: " + what)


def load(path):
    with open(path) as f:
        return json.load(f)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sim = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "a.json")
        p = subprocess.run([sim, "--quiet", "--inject-assert", "3", "--json", out], capture_output=True, text=True)
        if p.returncode != 4:
            fail(f"inject-assert: exit {p.returncode}, expected 4: {p.stderr}")
        if "eta_sim: eta assert index_out_of_range at " not in p.stderr or ".cpp:" not in p.stderr:
            fail(f"inject-assert: stderr does not name the assert and its place: {p.stderr}")
        if "PARTIAL RUN" not in p.stdout or "Table II" not in p.stdout:
            fail("inject-assert: the tables are missing or not marked partial")
        j = load(out)
        m = j["methods"]
        if not j["partial"] or len(m) != 1 or not m[0]["partial"] or len(m[0]["covered"]) != 2:
            fail(f"inject-assert: JSON partial {j['partial']}, methods {len(m)}, steps {len(m[0]['covered'])}")
        if not m[0]["stop_reason"].startswith("assert: index_out_of_range at "):
            fail(f"inject-assert: stop_reason {m[0]['stop_reason']}")

        out = os.path.join(tmp, "t.json")
        p = subprocess.run([sim, "--quiet", "--method", "intdirtgt", "--time-limit", "0.000001", "--json", out],
                           capture_output=True, text=True)
        j = load(out)
        if p.returncode != 4 or not j["partial"] or len(j["methods"][0]["covered"]) != 1 or \
                j["methods"][0]["stop_reason"] != "time_limit":
            fail(f"time limit: exit {p.returncode}, {j['methods'][0].get('stop_reason')}")

        out = os.path.join(tmp, "s.json")
        proc = subprocess.Popen([sim, "--method", "intdirtgt", "--steps", "100000", "--json", out],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        for line in proc.stderr:  # wait for step 2 to finish, then ask it to stop
            if "intdirtgt step 2/" in line:
                proc.send_signal(signal.SIGTERM)
                break
        proc.stderr.read()
        rc = proc.wait(timeout=600)
        j = load(out)
        m = j["methods"][0]
        if rc != 4 or not j["partial"] or m["stop_reason"] != "signal" or len(m["covered"]) < 2 or m["violations"]:
            fail(f"SIGTERM: exit {rc}, partial {j['partial']}, reason {m.get('stop_reason')}, steps {len(m['covered'])}")
        steps_after_signal = len(m["covered"])

        p = subprocess.run([sim, "--quiet", "--trap-on-assert", "--inject-assert", "2"], capture_output=True, text=True)
        if p.returncode != -signal.SIGILL:
            fail(f"trap-on-assert: exit {p.returncode}, expected the trap (SIGILL)")
    print(f"OK: an assert stops the run with its place (2 of 5 steps kept), the time limit and SIGTERM stop it "
          f"after the step under way ({steps_after_signal} steps kept), all written as partial JSON and tables "
          f"with exit 4; --trap-on-assert traps")


if __name__ == "__main__":
    main()
