#include "eta/sim/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "eta/sim/truth.hpp"
#include "eta/wire/codec.hpp"

namespace eta::sim {
namespace {

std::string fmt(double v, int prec = 1) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}
double max_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = x > m ? x : m;
  return m;
}
std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}
const MethodResult* find(const RunReport& r, Method m) {
  for (const auto& x : r.methods) {
    if (x.method == m) return &x;
  }
  return nullptr;
}

}  // namespace

const char* method_long_name(Method m) {
  switch (m) {
    case Method::Cgo: return "CGO";
    case Method::Int: return "ETA w/Int.";
    case Method::Dir: return "ETA w/Dir.";
    case Method::IntDir: return "ETA w/Int.Dir.";
    case Method::IntDirTgt: return "ETA w/Int.Dir.Tgt";
  }
  return "?";
}

void print_tables(const RunReport& r, std::ostream& os) {
  for (const auto& m : r.methods) {
    if (m.partial) {
      os << "PARTIAL RUN: " << method_long_name(m.method) << " stopped after " << m.steps.size() << " of " << r.options.steps
         << " steps (" << m.stop_reason << "); the tables hold the finished steps\n\n";
    }
  }
  os << "Table II: targets covered / known per step\n";
  os << std::left << std::setw(20) << "method";
  const int steps = r.options.steps;
  for (int s = 1; s <= steps; ++s) os << std::setw(7) << ("t" + std::to_string(s));
  os << "\n";
  bool unsolved = false;
  for (const auto& m : r.methods) {
    os << std::setw(20) << method_long_name(m.method);
    for (const auto& st : m.steps) {
      os << std::setw(7) << (std::to_string(st.covered) + "/" + std::to_string(st.known) + (st.unsolved > 0 ? "*" : ""));
      unsolved = unsolved || st.unsolved > 0;
    }
    os << "\n";
  }
  if (unsolved) os << "* a solve without an answer in that step (see the warnings): those robots did not move by a plan\n";
  os << "\nTable I: planning time per period [ms] (ETA: per robot, local solve + update; CGO: the whole team, every\n"
        "group solve of the period)\n";
  os << std::setw(20) << "method" << std::setw(12) << "median" << std::setw(12) << "max" << std::setw(12) << "calls"
     << "\n";
  for (const auto& m : r.methods) {
    os << std::setw(20) << method_long_name(m.method) << std::setw(12) << fmt(median(m.plan_us) / 1000, 2) << std::setw(12)
       << fmt(max_of(m.plan_us) / 1000, 2) << std::setw(12) << m.plan_us.size() << "\n";
  }
  const MethodResult* cgo = find(r, Method::Cgo);
  if (cgo != nullptr) {
    for (const auto& m : r.methods) {
      if (m.method == Method::Cgo || m.plan_us.empty()) continue;
      const double eta = median(m.plan_us);
      os << "CGO / " << method_long_name(m.method) << " (median time ratio): " << fmt(eta > 0 ? median(cgo->plan_us) / eta : 0, 0)
         << "\n";
    }
    std::vector<double> all, groups;
    for (const auto& g : cgo->solves) {
      all.push_back(g.time_us);
      if (g.robots > 1) groups.push_back(g.time_us);
    }
    os << "CGO per group solve [ms]: median " << fmt(median(all) / 1000, 2) << ", max " << fmt(max_of(all) / 1000, 2) << " ("
       << all.size() << " solves); groups of 2 or more robots: median " << fmt(median(groups) / 1000, 2) << " (" << groups.size()
       << ")\n";
    int proven = 0;
    for (const auto& g : cgo->solves) proven += g.status == milp::MilpStatus::Optimal ? 1 : 0;
    os << "CGO solves proven optimal within " << r.options.cgo_nodes << " nodes: " << proven << " of " << cgo->solves.size()
       << "\n";
  }
  os << "\nMessages and links (ETA methods)\n";
  os << std::setw(20) << "method" << std::setw(12) << "frames/rp" << std::setw(12) << "bytes/rp" << std::setw(10) << "maxframe"
     << std::setw(10) << "sent" << std::setw(10) << "delivered" << std::setw(8) << "lost" << std::setw(8) << "dup"
     << std::setw(8) << "corrupt" << std::setw(8) << "delay" << std::setw(10) << "conflicts" << "\n";
  for (const auto& m : r.methods) {
    if (m.method == Method::Cgo) continue;
    const auto& t = m.link_total;
    os << std::setw(20) << method_long_name(m.method) << std::setw(12) << fmt(m.frames_per_robot_period) << std::setw(12)
       << fmt(m.bytes_per_robot_period) << std::setw(10) << m.max_frame_bytes << std::setw(10) << t.sent << std::setw(10)
       << t.delivered << std::setw(8) << t.lost << std::setw(8) << t.duplicated << std::setw(8) << t.corrupted << std::setw(8)
       << t.delayed << std::setw(10) << m.conflicts << "\n";
  }
  for (const auto& m : r.methods) {
    if (m.method == Method::Cgo) continue;
    std::ostringstream drops;
    for (std::size_t d = 1; d < static_cast<std::size_t>(wire::Drop::kCount); ++d) {
      if (m.frames_dropped[d] != 0) drops << ' ' << wire::to_string(static_cast<wire::Drop>(d)) << '=' << m.frames_dropped[d];
    }
    if (!drops.str().empty()) os << "frames dropped by receivers, " << method_name(m.method) << ":" << drops.str() << "\n";
    if (r.options.attack.kind != Attack::None) {
      os << "attacker frames, " << method_name(m.method) << ": injected " << m.attack_injected << ", accepted "
         << m.attack_accepted << (r.options.authenticate ? " (frames authenticated)" : " (no authentication)") << "\n";
    }
  }
  int violations = 0, blocked = 0;
  for (const auto& m : r.methods) {
    violations += m.violations;
    blocked += m.blocked;
  }
  os << "\nInvariant violations (out of bounds, inside an obstacle, over the speed budget): " << violations << "\n";
  os << "Moves cut short by an obstacle the robot did not know (it stopped in front of it): " << blocked << "\n";
  os << "trace hash " << hex(r.trace_hash) << " (seed " << r.options.seed << ")\n";
}

std::size_t print_warnings(const RunReport& r, const char* program, std::ostream& os, std::size_t limit) {
  std::size_t n = 0;
  for (const auto& m : r.methods) {
    for (std::size_t k = 0; k < m.warnings.size() && k < limit; ++k) os << program << ": warning: " << m.warnings[k] << "\n";
    if (m.warnings.size() > limit) {
      os << program << ": warning: " << method_name(m.method) << ": " << m.warnings.size() - limit << " more solves without an answer\n";
    }
    n += m.warnings.size();
  }
  return n;
}

namespace {
/// v rounded to `decimals` places (the JSON's figures carry the tables' precision).
double rounded(double v, int decimals) {
  const double f = std::pow(10.0, decimals);
  return std::isfinite(v) ? std::round(v * f) / f : v;
}
nlohmann::ordered_json overflow_json(const MethodResult& m) {
  const planner::OverflowCounts& o = m.overflow;
  nlohmann::ordered_json j;
  planner::OverflowCounts::each(o, [&j](const char* name, std::uint32_t v) { j[name] = v; });
  j["cgo_targets_left_out"] = m.cgo_targets_left_out;
  j["cgo_obstacles_left_out"] = m.cgo_obstacles_left_out;
  j["cgo_groups_split"] = m.cgo_groups_split;
  j["total"] = o.total() + m.cgo_targets_left_out + m.cgo_obstacles_left_out + m.cgo_groups_split;
  return j;
}
}  // namespace

namespace {

/// One method's results: per step, per solve, the messages, the overflow counts.
nlohmann::ordered_json method_json(const MethodResult& m, const SimOptions& options) {
  using Json = nlohmann::ordered_json;
  Json a;
  a["name"] = method_name(m.method);
  a["partial"] = m.partial;
  if (m.partial) a["stop_reason"] = m.stop_reason;
  auto list = [&](auto f) {
    Json l = Json::array();
    for (const auto& st : m.steps) l.push_back(f(st));
    return l;
  };
  a["covered"] = list([](const StepRecord& s) { return s.covered; });
  a["known"] = list([](const StepRecord& s) { return s.known; });
  a["objective"] = list([](const StepRecord& s) { return s.objective; });
  a["connected"] = list([](const StepRecord& s) { return s.connected; });
  a["unsolved"] = list([](const StepRecord& s) { return s.unsolved; });
  a["apart"] = list([](const StepRecord& s) { return s.apart; });
  a["outside"] = list([](const StepRecord& s) { return s.outside; });
  a["explored_area"] = list([](const StepRecord& s) { return rounded(s.explored_area, 6); });
  a["cgo_objective"] = list([](const StepRecord& s) { return s.cgo_objective; });
  a["round_objective"] = list([](const StepRecord& s) { return Json(s.round_objective); });
  // Per robot and period (ETA) or per period for the whole team (CGO); and per solve.
  std::vector<double> solve_us;
  for (const auto& g : m.solves) solve_us.push_back(g.time_us);
  a["plan_time_us_median"] = rounded(median(m.plan_us), 1);
  a["plan_time_us_max"] = rounded(max_of(m.plan_us), 1);
  a["solve_time_us_median"] = rounded(median(solve_us), 1);
  a["solve_time_us_max"] = rounded(max_of(solve_us), 1);
  a["warnings"] = m.warnings;
  a["violations"] = m.violations;
  a["conflicts"] = m.conflicts;
  a["blocked"] = m.blocked;
  a["frames_per_robot_period"] = rounded(m.frames_per_robot_period, 3);
  a["bytes_per_robot_period"] = rounded(m.bytes_per_robot_period, 3);
  a["max_frame_bytes"] = m.max_frame_bytes;
  a["trace_hash"] = hex(m.trace_hash);
  a["authenticated"] = options.authenticate;
  a["attack_injected"] = m.attack_injected;
  a["attack_accepted"] = m.attack_accepted;
  a["overflow"] = overflow_json(m);
  Json dropped;
  for (std::size_t d = 1; d < static_cast<std::size_t>(wire::Drop::kCount); ++d) {
    dropped[wire::to_string(static_cast<wire::Drop>(d))] = m.frames_dropped[d];
  }
  a["dropped"] = dropped;
  a["shrinks"] = m.shrinks;
  a["factorizations"] = m.factorizations;
  a["forced_factorizations"] = m.forced_factorizations;
  a["factor_peak"] = m.factor_peak;
  Json solves = Json::array();
  for (const auto& g : m.solves) {
    Json q;
    q["step"] = g.step;
    q["who"] = g.group;
    q["round"] = g.round;
    q["robots"] = g.robots;
    q["status"] = milp::to_string(g.status);
    q["nodes"] = g.nodes;
    q["pivots"] = g.pivots;
    q["rows"] = g.rows;
    q["cols"] = g.cols;
    q["binaries"] = g.binaries;
    q["binaries_naive"] = g.binaries_naive;
    q["objective"] = rounded(g.objective, 1);
    q["bound"] = rounded(g.bound, 1);
    q["gap"] = std::isfinite(g.gap) ? Json(rounded(g.gap, 3)) : Json(nullptr);
    q["alpha"] = g.alpha;
    q["time_us"] = rounded(g.time_us, 1);
    solves.push_back(std::move(q));
  }
  a["solves"] = std::move(solves);
  return a;
}

/// The ETA methods' link statistics (totals and per directed link).
nlohmann::ordered_json link_stats_json(const RunReport& r) {
  using Json = nlohmann::ordered_json;
  Json links = Json::array();
  for (const auto& m : r.methods) {
    if (m.method == Method::Cgo) continue;
    Json l;
    l["method"] = method_name(m.method);
    l["sent"] = m.link_total.sent;
    l["delivered"] = m.link_total.delivered;
    l["lost"] = m.link_total.lost;
    l["duplicated"] = m.link_total.duplicated;
    l["corrupted"] = m.link_total.corrupted;
    l["delayed"] = m.link_total.delayed;
    Json per = Json::array();
    for (const auto& [key, v] : m.links) {
      per.push_back(Json{{"from", key.first}, {"to", key.second}, {"sent", v.sent}, {"delivered", v.delivered}, {"lost", v.lost}});
    }
    l["links"] = std::move(per);
    links.push_back(std::move(l));
  }
  return links;
}

}  // namespace

void write_json(const RunReport& r, std::ostream& os) {
  using Json = nlohmann::ordered_json;
  Json j;
  j["scenario"] = r.scenario != nullptr ? r.scenario->name : "";
  j["seed"] = r.options.seed;
  j["steps"] = r.options.steps;
  j["rounds"] = r.options.rounds;
  j["loss"] = r.loss_spec;
  if (r.scenario != nullptr) {
    const auto& b = r.scenario->box;
    j["box"] = {b.lo.x, b.lo.y, b.hi.x, b.hi.y};
    // Targets existing, summed over the periods run: what "known" counts against.
    long periods = 0;
    for (int step = 1; step <= r.options.steps; ++step) {
      for (const auto& t : r.scenario->targets) periods += t.exists(step) ? 1 : 0;
    }
    j["target_periods"] = periods;
    j["target_periods_reachable"] = reachable_target_periods(*r.scenario, r.options.steps);
  }
  j["trace_hash"] = hex(r.trace_hash);
  bool partial = false;
  for (const auto& m : r.methods) partial = partial || m.partial;
  j["partial"] = partial;
  Json methods = Json::array();
  for (const auto& m : r.methods) methods.push_back(method_json(m, r.options));
  j["methods"] = std::move(methods);
  j["link_stats"] = link_stats_json(r);
  // Non-finite numbers are written as null; invalid UTF-8 in a name is replaced, never an error.
  os << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

std::string step_svg(const Scenario& s, const MethodResult& m, std::size_t k) {
  const StepRecord& st = m.steps[k];
  // A margin of the largest range: circles of robots at the box's edge stay whole.
  double reach = 0;
  for (const auto& q : s.robots) reach = std::max(reach, std::max(q.comm, q.sensing));
  const double scale = 50, pad = 20 + reach * scale;
  const double w = (s.box.hi.x - s.box.lo.x) * scale, h = (s.box.hi.y - s.box.lo.y) * scale;
  auto X = [&](double x) { return fmt(pad + (x - s.box.lo.x) * scale, 1); };
  auto Y = [&](double y) { return fmt(pad + (s.box.hi.y - y) * scale, 1); };  // y up
  auto L = [&](double d) { return fmt(d * scale, 1); };
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(w + 2 * pad + 180, 0) << "\" height=\""
    << fmt(h + 2 * pad, 0) << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<title>" << method_name(m.method) << " step " << st.step << "</title>\n";
  o << "<rect id=\"environment\" x=\"" << pad << "\" y=\"" << pad << "\" width=\"" << fmt(w, 1) << "\" height=\"" << fmt(h, 1)
    << "\" fill=\"#ffffff\" stroke=\"#000000\"/>\n";
  o << "<g id=\"explored\">\n";
  for (const auto& e : st.explored) {
    o << "<rect class=\"explored\" x=\"" << X(e.lo.x) << "\" y=\"" << Y(e.hi.y) << "\" width=\"" << L(e.hi.x - e.lo.x)
      << "\" height=\"" << L(e.hi.y - e.lo.y) << "\" fill=\"#d8ecd8\" stroke=\"none\"/>\n";
  }
  o << "</g>\n<g id=\"obstacles\">\n";
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto& r = s.obstacles[i];
    const bool known = i < st.obstacle_known.size() && st.obstacle_known[i];
    o << "<rect class=\"obstacle\" x=\"" << X(r.lo.x) << "\" y=\"" << Y(r.hi.y) << "\" width=\"" << L(r.hi.x - r.lo.x)
      << "\" height=\"" << L(r.hi.y - r.lo.y) << "\" fill=\"" << (known ? "#555555" : "#aaaaaa") << "\"/>\n";
  }
  o << "</g>\n<g id=\"links\">\n";
  for (std::size_t i = 0; i < st.after.size(); ++i) {
    for (std::size_t j = i + 1; j < st.after.size(); ++j) {
      const double c = std::min(s.robots[i].comm, s.robots[j].comm);
      if (std::hypot(st.after[i].x - st.after[j].x, st.after[i].y - st.after[j].y) <= c) {
        o << "<line class=\"link\" x1=\"" << X(st.after[i].x) << "\" y1=\"" << Y(st.after[i].y) << "\" x2=\"" << X(st.after[j].x)
          << "\" y2=\"" << Y(st.after[j].y) << "\" stroke=\"#3366cc\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>\n";
      }
    }
  }
  o << "</g>\n<g id=\"robots\">\n";
  for (std::size_t i = 0; i < st.after.size(); ++i) {
    const auto& r = s.robots[i];
    const auto& p = st.after[i];
    o << "<line class=\"move\" x1=\"" << X(st.before[i].x) << "\" y1=\"" << Y(st.before[i].y) << "\" x2=\"" << X(p.x)
      << "\" y2=\"" << Y(p.y) << "\" stroke=\"#999999\" stroke-width=\"1\"/>\n";
    o << "<circle class=\"comm\" cx=\"" << X(p.x) << "\" cy=\"" << Y(p.y) << "\" r=\"" << L(r.comm)
      << "\" fill=\"none\" stroke=\"#3366cc\" stroke-opacity=\"0.25\"/>\n";
    o << "<circle class=\"sensing\" cx=\"" << X(p.x) << "\" cy=\"" << Y(p.y) << "\" r=\"" << L(r.sensing)
      << "\" fill=\"#ffcc00\" fill-opacity=\"0.15\" stroke=\"#cc9900\"/>\n";
    o << "<circle class=\"robot\" cx=\"" << X(p.x) << "\" cy=\"" << Y(p.y) << "\" r=\"4\" fill=\"#cc3300\"/>\n";
    o << "<text x=\"" << fmt(std::stod(X(p.x)) + 5, 1) << "\" y=\"" << fmt(std::stod(Y(p.y)) - 5, 1) << "\">r" << r.id
      << "</text>\n";
  }
  o << "</g>\n<g id=\"targets\">\n";
  for (std::size_t k2 = 0; k2 < st.target_pos.size(); ++k2) {
    const auto& p = st.target_pos[k2];
    const bool cov = st.target_covered[k2];
    const std::string colour = !st.target_known[k2] ? "#bbbbbb" : (cov ? "#009900" : "#cc0000");
    o << "<rect class=\"target\" x=\"" << fmt(std::stod(X(p.x)) - 5, 1) << "\" y=\"" << fmt(std::stod(Y(p.y)) - 5, 1)
      << "\" width=\"10\" height=\"10\" fill=\"" << colour << "\"/>\n";
    o << "<text x=\"" << fmt(std::stod(X(p.x)) + 7, 1) << "\" y=\"" << fmt(std::stod(Y(p.y)) + 12, 1) << "\">t"
      << st.target_id[k2] << (st.target_required[k2] > 1 ? " (x" + std::to_string(st.target_required[k2]) + ")" : "")
      << (cov ? " covered" : "") << "</text>\n";
  }
  o << "</g>\n";
  const double lx = w + 2 * pad + 5;
  o << "<g id=\"legend\"><text x=\"" << lx << "\" y=\"30\" font-weight=\"bold\">" << method_name(m.method) << ", step "
    << st.step << "</text>\n";
  o << "<text x=\"" << lx << "\" y=\"50\">covered " << st.covered << " / known " << st.known << "</text>\n";
  o << "<text x=\"" << lx << "\" y=\"70\">green: covered target</text>\n<text x=\"" << lx
    << "\" y=\"85\">red: known, not covered</text>\n<text x=\"" << lx << "\" y=\"100\">grey: not known</text>\n";
  o << "<text x=\"" << lx << "\" y=\"120\">yellow disc: sensing</text>\n<text x=\"" << lx
    << "\" y=\"135\">blue circle: comm range</text>\n<text x=\"" << lx << "\" y=\"150\">dashed: link</text>\n";
  o << "<text x=\"" << lx << "\" y=\"165\">dark grey: known obstacle</text>\n<text x=\"" << lx
    << "\" y=\"180\">light green: explored</text></g>\n";
  o << "</svg>\n";
  return o.str();
}

std::string write_svgs(const RunReport& r, const std::string& dir) {
  for (const auto& m : r.methods) {
    for (std::size_t k = 0; k < m.steps.size(); ++k) {
      const std::string name = "step" + std::to_string(m.steps[k].step) + "_" + method_name(m.method) + ".svg";
      std::ofstream f(dir + "/" + name);
      if (!f) return "cannot write " + dir + "/" + name;
      f << step_svg(*r.scenario, m, k);
    }
  }
  std::ofstream f(dir + "/index.html");
  if (!f) return "cannot write " + dir + "/index.html";
  f << viewer_html(r);
  return "";
}

}  // namespace eta::sim
