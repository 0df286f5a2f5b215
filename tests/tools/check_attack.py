#!/usr/bin/env python3
"""Frame authentication and the simulator's attacker, end to end through eta_sim --json.

usage: check_attack.py ETA_SIM MODE [ARGS]
  equal             the paper run with --auth allocates exactly as without (positions, every score)
  attack SPEC       --auth and --attack SPEC: frames injected, none accepted, the allocation exactly
                    as without the attack (a dropped frame changes nothing), 0 violations
  threat SPEC       no authentication and --attack SPEC: the attacker's frames are accepted and the
                    allocation changes (what authentication prevents)
  soak              16 robots (generated), 1,000 periods, 20% loss, a restart every 50 periods, --auth
                    and a forge attack: 0 violations, 0 accepted, tables never overflow the peer
                    table, and a rerun (run alongside) gives the same trace hash
"""
import json
import os
import subprocess
import sys
import tempfile

SCORES = ["covered", "known", "objective", "connected", "apart", "outside"]


def run(sim, args, tmp, name):
    out = os.path.join(tmp, name + ".json")
    cmd = [sim, "--quiet", "--method", "intdirtgt", "--json", out] + args
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True), out, cmd


def result(proc_out):
    proc, out, cmd = proc_out
    _, err = proc.communicate()
    if proc.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {proc.returncode}: {err}")
    with open(out) as f:
        return json.load(f)["methods"][0], json.load(open(out))["trace_hash"]


def same_allocation(a, b):
    return all(a[k] == b[k] for k in SCORES)


def main():
    sim, mode = sys.argv[1], sys.argv[2]
    paper = ["--scenario", "paper", "--steps", "5"]
    with tempfile.TemporaryDirectory() as tmp:
        if mode == "equal":
            plain, _ = result(run(sim, paper, tmp, "plain"))
            auth, _ = result(run(sim, paper + ["--auth"], tmp, "auth"))
            if not auth["authenticated"] or plain["authenticated"]:
                sys.exit("FAIL: the JSON does not say which run authenticated")
            if not same_allocation(plain, auth):
                sys.exit(f"FAIL: --auth changed the allocation: {[(k, plain[k], auth[k]) for k in SCORES]}")
            print(f"OK: same allocation; frames/robot-period {plain['frames_per_robot_period']} -> "
                  f"{auth['frames_per_robot_period']}, bytes {plain['bytes_per_robot_period']} -> {auth['bytes_per_robot_period']}")
        elif mode in ("attack", "threat"):
            spec = sys.argv[3]
            auth = ["--auth"] if mode == "attack" else []
            base, _ = result(run(sim, paper + auth, tmp, "base"))
            hit, _ = result(run(sim, paper + auth + ["--attack", spec], tmp, "hit"))
            if hit["attack_injected"] == 0:
                sys.exit("FAIL: the attacker injected nothing")
            if hit["violations"] != 0:
                sys.exit(f"FAIL: {hit['violations']} invariant violations under attack")
            if mode == "attack":
                if hit["attack_accepted"] != 0:
                    sys.exit(f"FAIL: {hit['attack_accepted']} of {hit['attack_injected']} attacker frames accepted with --auth")
                if not same_allocation(base, hit):
                    sys.exit(f"FAIL: the attack changed the allocation: {[(k, base[k], hit[k]) for k in SCORES]}")
                print(f"OK: {spec}: {hit['attack_injected']} injected, 0 accepted, dropped {hit['dropped']}, allocation unchanged")
            else:
                if hit["attack_accepted"] == 0 or same_allocation(base, hit):
                    sys.exit(f"FAIL: without authentication {spec} should get in and change the allocation "
                             f"(accepted {hit['attack_accepted']})")
                print(f"OK: without authentication {spec}: {hit['attack_accepted']} of {hit['attack_injected']} accepted, "
                      f"covered {sum(base['covered'])} -> {sum(hit['covered'])}, objective {sum(base['objective'])} -> {sum(hit['objective'])}")
        elif mode == "soak":
            args = ["--scenario", "generated:16:1", "--steps", "1000", "--loss", "bernoulli:0.2", "--auth", "--attack", "forge:0.2"]
            for k in range(1, 20):  # robot (k - 1) mod 16 restarts at period 50 k
                args += ["--fault", f"restart:{(k - 1) % 16}@{50 * k}"]
            first, second = run(sim, args, tmp, "soak1"), run(sim, args, tmp, "soak2")
            a, ha = result(first)
            b, hb = result(second)
            problems = []
            if a["violations"]:
                problems.append(f"{a['violations']} invariant violations")
            if a["attack_injected"] == 0 or a["attack_accepted"]:
                problems.append(f"attacker: {a['attack_injected']} injected, {a['attack_accepted']} accepted")
            if a["overflow"]["peers_dropped"]:
                problems.append(f"{a['overflow']['peers_dropped']} frames found the peer table full")
            if any(a["unsolved"]):
                problems.append(f"{sum(a['unsolved'])} solves without an answer")
            if ha != hb:
                problems.append(f"rerun trace hash {hb} != {ha}")
            if problems:
                sys.exit("FAIL: soak: " + "; ".join(problems))
            print(f"OK: soak 16 robots x 1000 periods: 0 violations, {a['attack_injected']} attacker frames, 0 accepted, "
                  f"dropped {a['dropped']}, overflow {dict((k, v) for k, v in a['overflow'].items() if v)}, covered {sum(a['covered'])}"
                  f"/{sum(a['known'])}, trace hash {ha} twice")
        else:
            sys.exit(__doc__)


if __name__ == "__main__":
    main()
