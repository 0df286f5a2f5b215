// The run viewer: one self-contained HTML page (no network, no external scripts or fonts) with
// the run's data as a JSON island and a script that draws every method's panel for the chosen
// step side by side, the tables and the charts. `#step=N` opens it at step N; `#selftest` makes the script
// check itself and write the verdict into <pre id="selftest"> (read by tests/view/check_view.py).
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "eta/sim/report.hpp"
#include "eta/wire/codec.hpp"

namespace eta::sim {
namespace {

using Json = nlohmann::ordered_json;

/// A number for the page (non-finite: null).
Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json rect(const Rect2d& r) { return Json::array({num(r.lo.x), num(r.lo.y), num(r.hi.x), num(r.hi.y)}); }
Json point(const Point2d& p) { return Json::array({num(p.x), num(p.y)}); }

/// One step of a method for the page: the team before and after, the targets, the explored
/// ground, the known obstacles and the solve that decided each robot.
Json step_json(const StepRecord& st, const MethodResult& m) {
  Json k;
  k["step"] = st.step;
  k["covered"] = st.covered;
  k["known"] = st.known;
  k["connected"] = st.connected;
  k["apart"] = st.apart;
  k["explored_area"] = num(st.explored_area);
  k["unsolved"] = st.unsolved;
  Json before = Json::array(), after = Json::array(), targets = Json::array(), explored = Json::array();
  for (const auto& p : st.before) before.push_back(point(p));
  for (const auto& p : st.after) after.push_back(point(p));
  for (std::size_t q = 0; q < st.target_pos.size(); ++q) {
    targets.push_back(Json{{"id", st.target_id[q]}, {"x", num(st.target_pos[q].x)}, {"y", num(st.target_pos[q].y)},
                           {"required", st.target_required[q]}, {"known", st.target_known[q] ? 1 : 0},
                           {"covered", st.target_covered[q] ? 1 : 0}});
  }
  for (const auto& e : st.explored) explored.push_back(rect(e));
  k["before"] = std::move(before);
  k["after"] = std::move(after);
  k["targets"] = std::move(targets);
  k["explored"] = std::move(explored);
  Json known = Json::array();
  for (bool b : st.obstacle_known) known.push_back(b ? 1 : 0);
  k["obstacle_known"] = std::move(known);
  // The last solve (plan() or a re-solve, or the group's) that decided each robot this step.
  Json solve = Json::object();
  for (const GroupSolve& g : m.solves) {
    if (g.step != st.step) continue;
    for (std::uint16_t id : g.robot_ids) {
      solve[std::to_string(id)] = Json{{"status", milp::to_string(g.status)}, {"nodes", g.nodes}, {"objective", num(g.objective)},
                                       {"gap", num(g.gap)}, {"round", g.round}, {"robots", g.robots}};
    }
  }
  k["solve"] = std::move(solve);
  return k;
}

/// The run as the page's data island. Escaped by the JSON library, and every '<' as \u003c, so
/// that no name can close the <script> element.
std::string run_json(const RunReport& r) {
  const Scenario& s = *r.scenario;
  Json j;
  j["scenario"] = s.name;
  j["seed"] = r.options.seed;
  j["loss"] = r.loss_spec;
  j["rounds"] = r.options.rounds;
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.trace_hash));
  j["trace_hash"] = hash;
  j["box"] = rect(s.box);
  j["tau"] = num(s.tau);
  j["cgo_nodes"] = r.options.cgo_nodes;
  Json robots = Json::array();
  for (const auto& q : s.robots) {
    robots.push_back(Json{{"id", q.id}, {"speed", num(q.speed)}, {"sensing", num(q.sensing)}, {"comm", num(q.comm)}});
  }
  j["robots"] = std::move(robots);
  Json obstacles = Json::array();
  for (const auto& o : s.obstacles) obstacles.push_back(rect(o));
  j["obstacles"] = std::move(obstacles);
  Json reasons = Json::array();
  for (std::size_t d = 0; d < static_cast<std::size_t>(wire::Drop::kCount); ++d) reasons.push_back(wire::to_string(static_cast<wire::Drop>(d)));
  j["drop_reasons"] = std::move(reasons);
  Json methods = Json::array();
  for (const MethodResult& m : r.methods) {
    const auto& t = m.link_total;
    Json a;
    a["name"] = method_name(m.method);
    a["long"] = method_long_name(m.method);
    a["plan_ms_median"] = num(median(m.plan_us) / 1000);
    double mx = 0;
    for (double v : m.plan_us) mx = v > mx ? v : mx;
    a["plan_ms_max"] = num(mx / 1000);
    a["calls"] = m.plan_us.size();
    a["frames_per_robot_period"] = num(m.frames_per_robot_period);
    a["bytes_per_robot_period"] = num(m.bytes_per_robot_period);
    a["max_frame"] = m.max_frame_bytes;
    a["sent"] = t.sent;
    a["delivered"] = t.delivered;
    a["lost"] = t.lost;
    a["duplicated"] = t.duplicated;
    a["corrupted"] = t.corrupted;
    a["delayed"] = t.delayed;
    a["conflicts"] = m.conflicts;
    a["violations"] = m.violations;
    a["partial"] = m.partial;
    a["dropped"] = Json(std::vector<std::uint64_t>(std::begin(m.frames_dropped), std::end(m.frames_dropped)));
    a["frames_sent"] = m.robot_frames_sent;
    a["frames_received"] = m.robot_frames_received;
    a["warnings"] = m.warnings;
    Json steps = Json::array();
    for (const StepRecord& st : m.steps) steps.push_back(step_json(st, m));
    a["steps"] = std::move(steps);
    methods.push_back(std::move(a));
  }
  j["methods"] = std::move(methods);
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string safe;
  for (char c : text) {
    if (c == '<') {
      safe += "\\u003c";
    } else {
      safe += c;
    }
  }
  return safe;
}

// The page's script. Plain ES2017, no libraries.
constexpr const char* kScript = R"JS(
"use strict";
const errors = [];
window.addEventListener("error", e => errors.push(String(e.message)));
const run = JSON.parse(document.getElementById("run-data").textContent);
const NS = "http://www.w3.org/2000/svg";
const colours = {cgo: "#444444", int: "#1f77b4", dir: "#ff7f0e", intdir: "#2ca02c", intdirtgt: "#d62728"};
const order = ["cgo", "int", "dir", "intdir", "intdirtgt"];
const methods = run.methods.slice().sort((a, b) => order.indexOf(a.name) - order.indexOf(b.name));
const steps = methods.length ? methods[0].steps.length : 0;
let at = 1, timer = null;
const shown = {};
methods.forEach(m => shown[m.name] = true);
function el(tag, attrs, parent) {
  const e = document.createElementNS(NS, tag);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}
function html(tag, attrs, parent, text) {
  const e = document.createElement(tag);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (text !== undefined) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}
const fix = (v, d) => (v === null || v === undefined) ? "-" : Number(v).toFixed(d);
// ---- panels ----
const box = run.box, bw = box[2] - box[0], bh = box[3] - box[1];
const margin = Math.max(0.5, ...run.robots.map(r => Math.max(r.comm, r.sensing)));
const tip = document.getElementById("tip");
function panel(m) {
  const div = html("div", {class: "panel", "data-method": m.name}, document.getElementById("panels"));
  if (methods.length <= 2) div.style.maxWidth = "760px";
  html("h3", {style: "color:" + colours[m.name]}, div, m.long);
  const svg = el("svg", {viewBox: (box[0] - margin) + " " + (-box[3] - margin) + " " + (bw + 2 * margin) + " " + (bh + 2 * margin),
                         width: "100%", class: "field"}, div);
  const label = html("div", {class: "label"}, div);
  return {m, div, svg, label};
}
function draw(p) {
  const m = p.m, st = m.steps[at - 1], svg = p.svg;
  while (svg.firstChild) svg.removeChild(svg.firstChild);
  const Y = y => -y;  // y up
  el("rect", {x: box[0], y: Y(box[3]), width: bw, height: bh, fill: "#fff", stroke: "#000", "stroke-width": 0.05}, svg);
  st.explored.forEach(e => el("rect", {x: e[0], y: Y(e[3]), width: e[2] - e[0], height: e[3] - e[1], fill: "#d8ecd8"}, svg));
  run.obstacles.forEach((o, k) => el("rect", {x: o[0], y: Y(o[3]), width: o[2] - o[0], height: o[3] - o[1],
                                              fill: st.obstacle_known[k] ? "#555" : "#aaa", class: "obstacle"}, svg));
  const pos = st.after, n = pos.length;
  for (let i = 0; i < n; ++i) {
    for (let j = i + 1; j < n; ++j) {
      const c = Math.min(run.robots[i].comm, run.robots[j].comm);
      if (Math.hypot(pos[i][0] - pos[j][0], pos[i][1] - pos[j][1]) <= c) {
        el("line", {x1: pos[i][0], y1: Y(pos[i][1]), x2: pos[j][0], y2: Y(pos[j][1]), stroke: "#3366cc",
                    "stroke-width": 0.04, "stroke-dasharray": "0.15 0.1", class: "link"}, svg);
      }
    }
  }
  for (let i = 0; i < n; ++i) {
    const trail = [m.steps[0].before[i]].concat(m.steps.slice(0, at).map(s => s.after[i]));
    el("polyline", {points: trail.map(q => q[0] + "," + Y(q[1])).join(" "), fill: "none", stroke: colours[m.name],
                    "stroke-opacity": 0.35, "stroke-width": 0.05, class: "trail"}, svg);
    el("line", {x1: st.before[i][0], y1: Y(st.before[i][1]), x2: pos[i][0], y2: Y(pos[i][1]), stroke: "#000",
                "stroke-width": 0.06, class: "move"}, svg);
    const r = run.robots[i];
    el("circle", {cx: pos[i][0], cy: Y(pos[i][1]), r: r.comm, fill: "none", stroke: "#3366cc", "stroke-opacity": 0.2,
                  "stroke-width": 0.03}, svg);
    el("circle", {cx: pos[i][0], cy: Y(pos[i][1]), r: r.sensing, fill: "#ffcc00", "fill-opacity": 0.15, stroke: "#cc9900",
                  "stroke-width": 0.03}, svg);
    const dot = el("circle", {cx: pos[i][0], cy: Y(pos[i][1]), r: 0.15, fill: "#cc3300", class: "robot", "data-robot": r.id}, svg);
    dot.addEventListener("mouseenter", ev => show_tip(ev, m, st, i));
    dot.addEventListener("mouseleave", () => tip.style.display = "none");
  }
  st.targets.forEach(t => {
    const c = !t.known ? "#bbb" : (t.covered ? "#090" : "#c00");
    el("rect", {x: t.x - 0.15, y: Y(t.y) - 0.15, width: 0.3, height: 0.3, fill: c, class: "target"}, svg);
    if (t.required > 1) {
      const tx = el("text", {x: t.x + 0.2, y: Y(t.y) - 0.2, "font-size": 0.45, fill: c}, svg);
      tx.textContent = "x" + t.required;
    }
  });
  p.div.setAttribute("data-step", String(at));
  p.label.textContent = "step " + st.step + ": covered " + st.covered + " / known " + st.known + ", connected pairs " +
                        st.connected + ", apart pairs " + st.apart + (st.unsolved ? ", " + st.unsolved + " solve(s) without an answer" : "");
  p.div.style.display = shown[m.name] ? "" : "none";
}
function show_tip(ev, m, st, i) {
  const r = run.robots[i], s = st.solve[String(r.id)];
  const lines = ["robot " + r.id + " (" + m.long + ", step " + st.step + ")",
                 "speed " + fix(r.speed, 2) + " m/s, sensing " + fix(r.sensing, 2) + " m, comm " + fix(r.comm, 2) + " m",
                 "at (" + fix(st.after[i][0], 2) + ", " + fix(st.after[i][1], 2) + ")"];
  if (s) {
    lines.push("last solve: " + s.status + (s.nodes ? ", " + s.nodes + " nodes" : "") +
               (s.robots ? ", objective " + fix(s.objective, 0) + ", gap " + fix(s.gap, 0) : "") + (s.round ? ", update round " + s.round : ""));
  }
  if (m.frames_sent.length > i) lines.push("frames sent " + m.frames_sent[i] + ", received " + m.frames_received[i] + " (whole run)");
  tip.textContent = lines.join("\n");
  tip.style.left = (ev.pageX + 12) + "px";
  tip.style.top = (ev.pageY + 12) + "px";
  tip.style.display = "block";
}
const panels = methods.map(panel);
function go(step) {
  at = Math.max(1, Math.min(steps, step));
  document.getElementById("slider").value = String(at);
  document.getElementById("step-label").textContent = "step " + at + " of " + steps;
  panels.forEach(draw);
}
// ---- controls ----
const slider = document.getElementById("slider");
slider.max = String(steps);
slider.addEventListener("input", () => go(Number(slider.value)));
document.getElementById("prev").addEventListener("click", () => go(at - 1));
document.getElementById("next").addEventListener("click", () => go(at + 1));
const play = document.getElementById("play");
play.addEventListener("click", () => {
  if (timer) { clearInterval(timer); timer = null; play.textContent = "play"; return; }
  play.textContent = "pause";
  timer = setInterval(() => go(at >= steps ? 1 : at + 1), 900);
});
const picks = document.getElementById("picks");
methods.forEach((m, k) => {
  const l = html("label", {}, picks);
  const c = html("input", {type: "checkbox", "data-method": m.name}, l);
  c.checked = true;
  c.addEventListener("change", () => { shown[m.name] = c.checked; go(at); });
  l.appendChild(document.createTextNode(" " + (k + 1) + " " + m.long + "  "));
});
document.addEventListener("keydown", e => {
  if (e.key === "ArrowLeft") go(at - 1);
  else if (e.key === "ArrowRight") go(at + 1);
  else if (e.key >= "1" && e.key <= String(methods.length)) {
    const c = picks.querySelectorAll("input")[Number(e.key) - 1];
    c.checked = !c.checked;
    c.dispatchEvent(new Event("change"));
  }
});
// ---- tables ----
function table(parent, caption, head, rows, id) {
  const t = html("table", {id: id}, parent);
  html("caption", {}, t, caption);
  const tr = html("tr", {}, t);
  head.forEach(h => html("th", {}, tr, h));
  rows.forEach(r => {
    const row = html("tr", {}, t);
    r.forEach((v, k) => html(k ? "td" : "th", {}, row, String(v)));
  });
  return t;
}
const tables = document.getElementById("tables");
table(tables, "Table II: targets covered / known per step (* a solve without an answer)",
      ["method"].concat(Array.from({length: steps}, (_, k) => "t" + (k + 1))),
      methods.map(m => [m.long].concat(m.steps.map(s => s.covered + "/" + s.known + (s.unsolved ? "*" : "")))), "table2");
table(tables, "Table I: planning time per period [ms] (ETA: per robot, plan and update; CGO: the whole team)",
      ["method", "median", "max", "calls"], methods.map(m => [m.long, fix(m.plan_ms_median, 2), fix(m.plan_ms_max, 2), m.calls]), "table1");
const eta = methods.filter(m => m.name !== "cgo");
if (eta.length) {
  table(tables, "Messages and links (ETA methods)",
        ["method", "frames/rp", "bytes/rp", "maxframe", "sent", "delivered", "lost", "dup", "corrupt", "delay", "conflicts"],
        eta.map(m => [m.long, fix(m.frames_per_robot_period, 1), fix(m.bytes_per_robot_period, 1), m.max_frame, m.sent, m.delivered,
                      m.lost, m.duplicated, m.corrupted, m.delayed, m.conflicts]), "messages");
}
// ---- charts ----
function chart(parent, title, value, id) {
  const W = 320, H = 180, L = 40, B = 24;
  const div = html("div", {class: "chart"}, parent);
  html("h4", {}, div, title);
  const svg = el("svg", {width: W, height: H, id: id, viewBox: "0 0 " + W + " " + H}, div);
  let hi = 1;
  methods.forEach(m => m.steps.forEach(s => hi = Math.max(hi, value(s))));
  const x = k => L + (steps > 1 ? (k * (W - L - 10)) / (steps - 1) : (W - L) / 2);
  const y = v => H - B - (v / hi) * (H - B - 10);
  el("line", {x1: L, y1: H - B, x2: W - 5, y2: H - B, stroke: "#000"}, svg);
  el("line", {x1: L, y1: 10, x2: L, y2: H - B, stroke: "#000"}, svg);
  [0, hi].forEach(v => { const t = el("text", {x: L - 4, y: y(v) + 4, "text-anchor": "end", "font-size": 10}, svg); t.textContent = fix(v, v % 1 ? 1 : 0); });
  for (let k = 0; k < steps; ++k) { const t = el("text", {x: x(k), y: H - 8, "text-anchor": "middle", "font-size": 10}, svg); t.textContent = k + 1; }
  methods.forEach(m => el("polyline", {points: m.steps.map((s, k) => x(k) + "," + y(value(s))).join(" "), fill: "none",
                                        stroke: colours[m.name], "stroke-width": 2, class: "series", "data-method": m.name}, svg));
}
const charts = document.getElementById("charts");
chart(charts, "targets covered", s => s.covered, "chart-covered");
chart(charts, "targets known", s => s.known, "chart-known");
chart(charts, "robot pairs connected (C)", s => s.connected, "chart-connected");
chart(charts, "robot pairs apart (A)", s => s.apart, "chart-apart");
chart(charts, "area explored [m\u00b2]", s => s.explored_area, "chart-explored");
const drops = eta.filter(m => m.dropped.some(v => v > 0));
if (drops.length) {
  table(charts, "frames dropped by receivers, by reason", ["method"].concat(run.drop_reasons.slice(1)),
        drops.map(m => [m.long].concat(m.dropped.slice(1))), "drops");
}
const warn = [].concat(...methods.map(m => m.warnings));
if (warn.length) html("pre", {class: "warnings"}, document.getElementById("tables"), warn.join("\n"));
// ---- legend and run ----
document.getElementById("run").textContent = "scenario " + run.scenario + ", seed " + run.seed + ", loss " + run.loss + ", " +
    run.rounds + " round(s), trace hash " + run.trace_hash + ", " + run.robots.length + " robots, " + steps + " steps";
const legend = document.getElementById("legend");
methods.forEach(m => { const s = html("span", {style: "color:" + colours[m.name]}, legend, "\u25a0 " + m.long + "  "); });
const start = /step=(\d+)/.exec(location.hash);  // index.html#step=4 opens at step 4
go(start ? Number(start[1]) : 1);
// ---- self test ----
if (location.hash === "#selftest") {
  const out = {errors: errors, panels: document.querySelectorAll(".panel").length, methods: methods.map(m => m.name), steps: steps,
               slider: [], table2: [], table1: []};
  const t0 = performance.now();
  for (let k = steps; k >= 1; --k) {
    slider.value = String(k);
    slider.dispatchEvent(new Event("input"));
    out.slider.push({step: k, panels: Array.from(document.querySelectorAll(".panel")).map(p => Number(p.getAttribute("data-step"))),
                     robots: Array.from(document.querySelectorAll(".panel")).map(p => p.querySelectorAll("circle.robot").length)});
  }
  document.querySelectorAll("#table2 tr").forEach((tr, k) => { if (k) out.table2.push(Array.from(tr.children).map(c => c.textContent)); });
  document.querySelectorAll("#table1 tr").forEach((tr, k) => { if (k) out.table1.push(Array.from(tr.children).map(c => c.textContent)); });
  out.redraw_ms = (performance.now() - t0) / Math.max(1, steps);  // per step change, every panel, table reads included
  out.charts = document.querySelectorAll(".chart polyline.series").length;
  out.drops = document.getElementById("drops") !== null;
  document.getElementById("selftest").textContent = JSON.stringify(out);
}
)JS";

constexpr const char* kStyle = R"CSS(
body { font-family: sans-serif; margin: 12px; }
#panels { display: flex; flex-wrap: wrap; gap: 8px; }
.panel { flex: 1 1 300px; max-width: 420px; border: 1px solid #ccc; padding: 4px; }
.panel h3 { margin: 2px 0; font-size: 14px; }
.label { font-size: 12px; }
#controls { margin: 8px 0; }
#tip { position: absolute; display: none; background: #ffffe8; border: 1px solid #999; padding: 4px 6px; font-size: 12px;
       white-space: pre; pointer-events: none; }
table { border-collapse: collapse; margin: 8px 16px 8px 0; font-size: 12px; display: inline-table; vertical-align: top; }
caption { text-align: left; font-weight: bold; padding: 2px 0; }
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
th:first-child { text-align: left; }
.chart { display: inline-block; margin: 4px 12px 4px 0; }
.chart h4 { margin: 2px 0; font-size: 12px; }
.warnings { color: #a00; font-size: 12px; }
#legend { font-size: 13px; }
)CSS";

}  // namespace

std::string viewer_html(const RunReport& r) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>eta run: "
    << (r.scenario != nullptr ? r.scenario->name : "") << "</title>\n<style>" << kStyle << "</style></head><body>\n";
  o << "<h1>eta run viewer</h1>\n<div id=\"run\"></div>\n<div id=\"legend\"></div>\n";
  o << "<div id=\"controls\"><button id=\"prev\">&larr;</button> <input id=\"slider\" type=\"range\" min=\"1\" max=\"1\" value=\"1\"> "
       "<button id=\"next\">&rarr;</button> <button id=\"play\">play</button> <span id=\"step-label\"></span> "
       "<span id=\"picks\"></span></div>\n";
  o << "<p style=\"font-size:12px\">Keys: left/right step, 1-5 show or hide a method. Green square: covered target, red: known, "
       "not covered, grey: not known; dark grey: known obstacle, light grey: not yet known; light green: explored; yellow disc: "
       "sensing, blue circle: radio range, dashed: link; thin line: the robot's trail, black: its move this step. Hover a "
       "robot for its solve.</p>\n";
  o << "<div id=\"panels\"></div>\n<div id=\"tables\"></div>\n<div id=\"charts\"></div>\n<div id=\"tip\"></div>\n"
       "<pre id=\"selftest\"></pre>\n";
  o << "<script type=\"application/json\" id=\"run-data\">" << (r.scenario != nullptr ? run_json(r) : "{}") << "</script>\n";
  o << "<script>" << kScript << "</script>\n</body></html>\n";
  return o.str();
}

}  // namespace eta::sim
