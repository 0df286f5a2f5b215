#!/usr/bin/env python3
"""Opens the run viewer (index.html of `eta_sim --svg` or `eta_team --svg`) in headless Chromium
and checks it against the run's JSON: the page's script ran without a console message or error,
one panel per method, the slider moves every panel to its step (with every robot drawn), Table II
and Table I hold the JSON's numbers, every chart has a line per method; a screenshot PNG is
written. The page runs its own self-test when opened with #selftest (see sim_host/src/viewer.cpp).

usage: check_view.py (sim ETA_SIM | team ETA_TEAM) WORKDIR [--loss MODEL] [--scenario S] [--steps N]
       [--method M] [--screenshot PNG]"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    sys.exit("check_view: chromium not found (scripts/install-deps.sh installs Debian's chromium)")


def browse(page, work, extra):
    """Runs headless Chromium on page; returns (stdout, console lines, seconds)."""
    profile = os.path.join(work, "chromium-profile")
    shutil.rmtree(profile, ignore_errors=True)
    cmd = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0",
           "--hide-scrollbars", "--window-size=1700,1000"] + extra + [page]
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    seconds = time.monotonic() - t0
    console = [l for l in r.stderr.splitlines() if "CONSOLE" in l]
    return r.stdout, console, seconds


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("kind", choices=["sim", "team"])
    ap.add_argument("tool")
    ap.add_argument("work")
    ap.add_argument("--scenario", default="paper")
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--method", default="all")
    ap.add_argument("--loss", default="")
    ap.add_argument("--udp-base", default="47900")
    ap.add_argument("--screenshot", default="")
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    out = os.path.join(a.work, "page")
    js = os.path.join(a.work, "run.json")
    if a.kind == "sim":
        cmd = [a.tool, "--scenario", a.scenario, "--method", a.method, "--steps", str(a.steps), "--svg", out, "--json", js, "--quiet"]
        if a.loss:
            cmd += ["--loss", a.loss]
    else:
        cmd = [a.tool, "--port", "udp", "--udp-base", a.udp_base, "--steps", str(a.steps), "--period-ms", "1500",
               "--logs", os.path.join(a.work, "logs"), "--svg", out, "--json", js]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    check(r.returncode == 0, "%s ran (%s)" % (os.path.basename(a.tool), r.stderr.strip()[-300:]))
    if r.returncode != 0:
        sys.exit(1)
    with open(js) as fh:
        run = json.load(fh)
    page = os.path.join(out, "index.html")
    size = os.path.getsize(page)
    with open(page) as fh:
        text = fh.read()
    bare = text.replace("http://www.w3.org/2000/svg", "")  # the SVG namespace name, not an address
    check(re.search(r'<script[^>]+src=|<link[^>]+href=|<img|https?://|@import|url\(', bare) is None,
          "the page is self-contained (no external script, stylesheet, image or address)")

    dom, console, seconds = browse("file://" + os.path.abspath(page) + "#selftest", a.work, ["--dump-dom"])
    print("page %d bytes, headless start, load and self-test %.1f s" % (size, seconds))
    check(not console, "no console message or error (%s)" % console[:3])
    m = re.search(r'<pre id="selftest">([^<]*)</pre>', dom)
    check(m is not None and m.group(1) != "", "the page's script ran its self-test")
    if not m or not m.group(1):
        sys.exit(1)
    st = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">"))
    methods = {x["name"]: x for x in run["methods"]}
    print("redraw after a step change: %.1f ms (every panel)" % st.get("redraw_ms", -1))
    check(st["errors"] == [], "no script error (%s)" % st["errors"])
    check(st["panels"] == len(run["methods"]), "one panel per method (%d panels, %d methods)" % (st["panels"], len(run["methods"])))
    check(sorted(st["methods"]) == sorted(methods), "the panels are the run's methods (%s)" % st["methods"])
    check(st["steps"] == a.steps, "the slider spans the run's steps (%d)" % st["steps"])
    moved_all = all(all(p == s["step"] for p in s["panels"]) for s in st["slider"])
    check(len(st["slider"]) == a.steps and moved_all, "moving the slider moves every panel to that step")
    counts = set(c for s in st["slider"] for c in s["robots"])
    check(len(counts) == 1 and counts.pop() > 0, "every panel draws every robot at every step")
    # Table II against the JSON (covered/known per step, * where a solve had no answer).
    rows = {row[0]: row[1:] for row in st["table2"]}
    long_names = {"cgo": "CGO", "int": "ETA w/Int.", "dir": "ETA w/Dir.", "intdir": "ETA w/Int.Dir.", "intdirtgt": "ETA w/Int.Dir.Tgt"}
    ok = True
    for name, mj in methods.items():
        want = ["%d/%d%s" % (c, k, "*" if u else "") for c, k, u in zip(mj["covered"], mj["known"], mj["unsolved"])]
        ok = ok and rows.get(long_names[name]) == want
    check(ok, "Table II holds the JSON's covered/known per step")
    # Table I: the per-period median in ms (JSON: microseconds) and the number of calls.
    t1 = {row[0]: row[1:] for row in st["table1"]}
    ok = True
    for name, mj in methods.items():
        row = t1.get(long_names[name])
        ok = ok and row is not None and abs(float(row[0]) - mj["plan_time_us_median"] / 1000) <= 0.006
    check(ok, "Table I holds the JSON's median planning time per period")
    check(st["charts"] == 5 * len(methods), "five charts with a line per method (%d lines)" % st["charts"])
    if a.loss:
        check(st.get("drops", False), "a lossy run shows the drops by reason")
    if a.screenshot:
        png = os.path.abspath(a.screenshot)
        if os.path.exists(png):
            os.remove(png)
        browse("file://" + os.path.abspath(page) + "#step=%d" % min(4, a.steps), a.work, ["--screenshot=" + png])
        with open(png, "rb") as fh:
            head = fh.read(8)
        check(head == b"\x89PNG\r\n\x1a\n" and os.path.getsize(png) > 20000,
              "a screenshot PNG is written (%s, %d bytes)" % (png, os.path.getsize(png)))
    print("%d failure(s)" % len(failures))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
