#!/usr/bin/env python3
"""Loss sweep of the ETA modes on the paper's scenario (`make loss-sweep`).

usage: loss_sweep.py ETA_SIM OUT_DIR [--steps N] [--seeds K]

For Bernoulli loss 0, 10, 20, 30, 45, 60, 80, 100 % and Gilbert-Elliott bursts of the same average
rate (bad state loses everything, bad->good 0.3 per frame or less at high rates, good->bad chosen
for the rate), K seeds
each, every ETA mode: targets covered (sum over the steps), connected pairs at the end of the
last step, conflicts (claims beyond a target's requirement) and invariant violations. Writes
OUT_DIR/loss_sweep.json, OUT_DIR/loss_sweep.md (the table, tables() of the JSON: docs/reliability.md
shows it through scripts/results.py) and OUT_DIR/loss_sweep.svg (covered vs loss, one line per
mode and model); exits 1 if any run has an invariant violation.
"""
import json
import os
import subprocess
import sys

LEVELS = [0, 10, 20, 30, 45, 60, 80, 100]
MODES = ["int", "dir", "intdir", "intdirtgt"]
MODELS = ("bernoulli", "burst")
PBG = 0.3


def spec(model, pct):
    p = pct / 100.0
    if model == "bernoulli":
        return "bernoulli:%g" % p
    if p >= 1:
        return "burst:1,0"
    pbg = min(PBG, 0.9 * (1 - p) / p)  # keeps good->bad a probability
    return "burst:%.6f,%.6f" % (p * pbg / (1 - p), pbg)


def tables(result):
    """The markdown table of a loss_sweep.json: per model and loss, each mode's means over the seeds."""
    rows = result["rows"]
    lines = ["| model | loss (%d periods, mean of %d seeds) | " % (result["steps"], result["seeds"]) +
             " | ".join("%s covered / conn / confl" % m for m in MODES) + " | violations |",
             "|---|---|" + "---|" * len(MODES) + "---|"]
    for model in MODELS:
        for pct in LEVELS:
            cells = [r for r in rows if r["model"] == model and r["loss"] == pct]
            lines.append("| %s | %d%% | " % (model, pct) + " | ".join(
                "%.1f / %.1f / %.1f" % (r["covered"], r["connected"], r["conflicts"]) for r in cells) +
                " | %d |" % sum(r["violations"] for r in cells))
    return lines


def main():
    sim, out = sys.argv[1], sys.argv[2]
    steps = int(sys.argv[sys.argv.index("--steps") + 1]) if "--steps" in sys.argv else 5
    seeds = int(sys.argv[sys.argv.index("--seeds") + 1]) if "--seeds" in sys.argv else 3
    os.makedirs(out, exist_ok=True)
    rows, violations = [], 0
    for model in MODELS:
        for pct in LEVELS:
            for mode in MODES:
                cov = conn = conf = viol = 0.0
                for seed in range(1, seeds + 1):
                    j = os.path.join(out, "run.json")
                    args = [sim, "--method", mode, "--steps", str(steps), "--seed", str(seed), "--quiet", "--json", j]
                    if pct > 0:
                        args += ["--loss", spec(model, pct)]
                    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
                    with open(j) as fh:
                        m = json.load(fh)["methods"][0]
                    cov += sum(m["covered"])
                    conn += m["connected"][-1]
                    conf += m["conflicts"]
                    viol += m["violations"]
                violations += int(viol)
                rows.append({"model": model, "loss": pct, "mode": mode, "covered": round(cov / seeds, 3),
                             "connected": round(conn / seeds, 3), "conflicts": round(conf / seeds, 3), "violations": int(viol)})
                r = rows[-1]
                print("%-9s %3d%% %-9s covered %5.1f connected %5.1f conflicts %5.1f violations %d" % (
                    model, pct, mode, r["covered"], r["connected"], r["conflicts"], r["violations"]), flush=True)
    result = {"steps": steps, "seeds": seeds, "rows": rows}
    with open(os.path.join(out, "loss_sweep.json"), "w") as f:
        json.dump(result, f, indent=1)
    with open(os.path.join(out, "loss_sweep.md"), "w") as f:
        f.write("\n".join(tables(result)) + "\n")
    W, H, L, B, T = 620, 380, 60, 50, 30
    ymax = max(r["covered"] for r in rows) or 1
    colours = {"int": "#999999", "dir": "#3366cc", "intdir": "#33aa33", "intdirtgt": "#cc3300"}
    X = lambda pct: L + pct / 100.0 * (W - L - 170)
    Y = lambda v: H - B - v / ymax * (H - B - T)
    with open(os.path.join(out, "loss_sweep.svg"), "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
                'font-family="sans-serif" font-size="11">\n<rect width="100%%" height="100%%" fill="white"/>\n' % (W, H))
        f.write('<text x="%d" y="18" font-weight="bold">targets covered over %d steps (mean of %d seeds) vs frame loss</text>\n' % (L, steps, seeds))
        f.write('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>\n' % (L, H - B, W - 170, H - B))
        f.write('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>\n' % (L, T, L, H - B))
        for pct in LEVELS:
            f.write('<text x="%.1f" y="%d">%d%%</text>\n' % (X(pct) - 8, H - B + 16, pct))
        for k in range(0, int(ymax) + 1, max(1, int(ymax) // 5)):
            f.write('<text x="20" y="%.1f">%d</text>\n' % (Y(k) + 4, k))
        legend = 40
        for model, dash in (("bernoulli", ""), ("burst", ' stroke-dasharray="5 3"')):
            for mode in MODES:
                pts = " ".join("%.1f,%.1f" % (X(r["loss"]), Y(r["covered"])) for r in rows if r["model"] == model and r["mode"] == mode)
                f.write('<polyline fill="none" stroke="%s" stroke-width="2"%s points="%s"/>\n' % (colours[mode], dash, pts))
                f.write('<text x="%d" y="%d" fill="%s">%s, %s</text>\n' % (W - 160, legend, colours[mode], mode, model))
                legend += 15
        f.write("</svg>\n")
    print("invariant violations in all runs: %d" % violations)
    sys.exit(1 if violations else 0)


if __name__ == "__main__":
    main()
