#include "eta/detail/hash.hpp"
#include "eta/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <type_traits>

#include "eta/model/cgo.hpp"
#include "eta/model/explored.hpp"
#include "eta/model/geometry.hpp"
#include "eta/planner/planner.hpp"
#include "eta/sim/milp_io.hpp"
#include "eta/sim/run_guard.hpp"
#include "eta/sim/truth.hpp"

namespace eta::sim {
namespace {

using T = eta::Scalar;
using TP = model::Point<T>;
using TR = model::Rect<T>;

// CGO's solver memory (host: megabytes are fine) holds the largest MILP of any group the library
// accepts: formulation_size() of ETA_MAX_ROBOTS robots with every world capacity full, for C over
// up to kCgoHops links, the most hops whose problem the solver's 16-bit indices address (6 with
// the default config.hpp). A group that still does not fit (more hops) is reported, not solved.
// One local-problem memory (LocalMemory in truth.hpp) is shared by every robot's planner, which
// use it one call at a time.
constexpr bool solver_addresses(const milp::ProblemSize& s) {
  return s.rows < milp::kKernelBit && s.rows + s.cols < milp::kNoIndex && s.nnz <= milp::kNoIndex;
}
constexpr milp::ProblemSize cgo_size(std::size_t hops) {
  return model::formulation_size(kMaxRobots, kMaxTargets, kMaxObstacles, kMaxExplored, hops);
}
constexpr std::size_t largest_cgo_hops() {
  std::size_t h = 1;
  while (h + 1 < kMaxRobots && solver_addresses(cgo_size(h + 1))) ++h;
  return h;
}
constexpr std::size_t kCgoHops = largest_cgo_hops();
constexpr milp::ProblemSize kCgoSize = solver_addresses(cgo_size(kCgoHops))
                                           ? cgo_size(kCgoHops)
                                           : milp::ProblemSize{milp::kKernelBit - 1, milp::kNoIndex - milp::kKernelBit, milp::kNoIndex};
constexpr std::size_t kCgoRows = kCgoSize.rows, kCgoCols = kCgoSize.cols, kCgoNnz = kCgoSize.nnz, kCgoNodes = 8192;
/// Scorings of the position search per heuristic call of a group solve (the planner's: 500).
constexpr std::uint32_t kCgoSearchEvaluations = 2000;

struct CgoMemory {
  milp::Problem<T, kCgoRows, kCgoCols, kCgoNnz> problem;
  milp::Workspace<T, kCgoRows, kCgoCols, kCgoNnz, kCgoNodes> workspace;
  model::PathWorkspace<T> paths;
  model::StartWorkspace<T, kCgoCols, kCgoNnz> start;
};

double now_us() {
  using namespace std::chrono;
  return static_cast<double>(duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count()) / 1000.0;
}

std::string export_problem(const std::string& dir, const std::string& name, const milp::ProblemView<T>& p) {
  if (dir.empty()) return "";
  std::ofstream f(dir + "/" + name + ".mps");
  if (!f) return "cannot write " + dir + "/" + name + ".mps";
  write_mps(p, f);
  return "";
}

/// What a step adds to a MethodResult besides its StepRecord, and the asserts before it.
struct StepMark {
  std::uint64_t asserts;
  std::size_t plan_calls, solves, warnings;
};
/// At the start of a step (and the injected assert of SimOptions::inject_assert_step).
StepMark begin_guarded_step(const SimOptions& o, int step, const MethodResult& out) {
  const StepMark m{assert_count(), out.plan_us.size(), out.solves.size(), out.warnings.size()};
  if (step == o.inject_assert_step) assert_failed(ErrorCode::IndexOutOfRange, __FILE__, __LINE__);
  return m;
}
/// After a step: true when the run stops here (run_guard.hpp). A step during which an assert
/// fired is not kept (nor its timings, solves and warnings); one that a signal or the time
/// limit ends is.
bool stop_after_step(MethodResult& out, const StepMark& mark) {
  const StopReason r = stop_requested();
  if (r == StopReason::None) return false;
  if (assert_count() != mark.asserts && !out.steps.empty()) {
    out.steps.pop_back();
    out.plan_us.resize(mark.plan_calls);
    out.solves.resize(mark.solves);
    out.warnings.resize(mark.warnings);
  }
  out.partial = true;
  out.stop_reason = r == StopReason::Assert ? "assert: " + first_assert() : to_string(r);
  return true;
}

constexpr const char* kPathsOverfull =
    "ground truth: more obstacles within one robot's reach than the exact path search holds (ETA_MAX_OBSTACLES)";

std::string check_capacity(const Scenario& s) {
  // More targets, obstacles or robots than a planner's stores or one MILP holds are the world's
  // business: the planners' stores and CGO's group worlds keep the nearest (and count the rest).
  if (s.targets.size() > 256) return "more than 256 targets (target ids are 0..255)";
  if (s.obstacles.size() > 4096) return "more than 4096 obstacles";
  if (s.k > static_cast<int>(kMaxNeighbours)) return "k larger than the compile-time ETA_MAX_NEIGHBOURS";
  for (const auto& t : s.targets) {
    if (t.path.empty()) return "a target without waypoints";
  }
  return "";
}

/// The communication groups of the team at its positions (direct link: distance <= min(c_i,
/// c_j), in the planner's Scalar as model::link_components computes them, for any team size),
/// numbered in order of their lowest robot; a group larger than one MILP's ETA_MAX_ROBOTS is
/// cut into parts of at most that many robots, in the order its flood fill reached them (each
/// part mostly connected). @return each part's robots (scenario indices, ascending); `split`
/// counts the groups that were cut.
std::vector<std::vector<std::size_t>> cgo_parts(const Scenario& s, const Truth& tr, std::uint64_t& split) {
  const std::size_t n = s.robots.size();
  std::vector<TP> at(n);
  std::vector<T> comm(n);
  for (std::size_t i = 0; i < n; ++i) {
    at[i] = to_scalar(tr.pos[i]);
    comm[i] = static_cast<T>(s.robots[i].comm);
  }
  std::vector<bool> seen(n, false);
  std::vector<std::vector<std::size_t>> parts;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (seen[seed]) continue;
    std::vector<std::size_t> order, stack{seed};
    seen[seed] = true;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      order.push_back(i);
      for (std::size_t j = 0; j < n; ++j) {
        if (seen[j]) continue;
        const T c = comm[i] < comm[j] ? comm[i] : comm[j];
        const T dx = at[i].x - at[j].x, dy = at[i].y - at[j].y;
        if (dx * dx + dy * dy <= c * c) {
          seen[j] = true;
          stack.push_back(j);
        }
      }
    }
    if (order.size() > kMaxRobots) ++split;
    for (std::size_t from = 0; from < order.size(); from += kMaxRobots) {
      std::vector<std::size_t> part(order.begin() + static_cast<std::ptrdiff_t>(from),
                                    order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), from + kMaxRobots)));
      std::sort(part.begin(), part.end());
      parts.push_back(std::move(part));
    }
  }
  return parts;
}

/// Of `items` (scenario indices, in scenario order), the `cap` nearest to any of `members` by
/// `distance(member, item)`, kept in scenario order. @return how many were left out.
template <typename Dist>
std::size_t keep_nearest(std::vector<std::size_t>& items, std::size_t cap, const std::vector<std::size_t>& members, Dist distance) {
  if (items.size() <= cap) return 0;
  std::vector<std::pair<double, std::size_t>> by;
  for (std::size_t q = 0; q < items.size(); ++q) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i : members) d = std::min(d, distance(i, items[q]));
    by.emplace_back(d, q);
  }
  std::stable_sort(by.begin(), by.end());
  std::vector<bool> keep(items.size(), false);
  for (std::size_t q = 0; q < cap; ++q) keep[by[q].second] = true;
  std::vector<std::size_t> kept;
  for (std::size_t q = 0; q < items.size(); ++q) {
    if (keep[q]) kept.push_back(items[q]);
  }
  const std::size_t left = items.size() - kept.size();
  items = std::move(kept);
  return left;
}

/// CGO's plan for `step` from the ground truth now (obstacles sensed): one MILP per
/// communication group (cgo_parts) over the group's united knowledge: of more known targets or
/// obstacles than one MILP holds, those nearest to the group's robots (counted in
/// out.cgo_*_left_out). Each group solve goes to out.solves (and rec.plan_us, rec.unsolved,
/// out.warnings); plan gets every robot's end position (a group without an answer stays where
/// it is). @return empty, else an export error.
std::string cgo_plan(const Scenario& s, const Truth& tr, int step, const SimOptions& o, CgoMemory& mem, std::vector<Point2d>& plan,
                     StepRecord& rec, MethodResult& out, std::size_t& groups) {
  const std::vector<std::vector<std::size_t>> parts = cgo_parts(s, tr, out.cgo_groups_split);
  groups = parts.size();
  plan = tr.pos;
  for (std::size_t g = 0; g < groups; ++g) {
    // The group's united knowledge.
    const std::vector<std::size_t>& members = parts[g];
    model::World<T> gw;
    gw.box = to_scalar(s.box);
    gw.tau = static_cast<T>(s.tau);
    for (std::size_t i : members) {
      const auto& r = s.robots[i];
      (void)gw.robots.push_back(model::Robot<T>{r.id, to_scalar(tr.pos[i]), static_cast<T>(r.speed), static_cast<T>(r.sensing),
                                                static_cast<T>(r.comm)});
    }
    std::vector<std::size_t> targets, obstacles;
    for (std::size_t k = 0; k < s.targets.size(); ++k) {
      bool seen = false;
      for (std::size_t i : members) seen = seen || tr.senses(i, s.targets[k], step);
      if (seen) targets.push_back(k);
    }
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      bool kn = false;
      for (std::size_t i : members) kn = kn || tr.knows_obstacle[i][k];
      if (kn) obstacles.push_back(k);
    }
    out.cgo_targets_left_out += keep_nearest(targets, kMaxTargets, members, [&](std::size_t i, std::size_t k) {
      const Point2d p = s.targets[k].at(step * s.tau, s.tau);
      return std::hypot(p.x - tr.pos[i].x, p.y - tr.pos[i].y);
    });
    out.cgo_obstacles_left_out += keep_nearest(obstacles, kMaxObstacles, members,
                                               [&](std::size_t i, std::size_t k) { return dist_to_rect(tr.pos[i], s.obstacles[k]); });
    for (std::size_t k : targets) {
      (void)gw.targets.push_back(model::Target<T>{s.targets[k].id, to_scalar(s.targets[k].at(step * s.tau, s.tau)), s.targets[k].required});
    }
    for (std::size_t k : obstacles) (void)gw.obstacles.push_back(to_scalar(s.obstacles[k]));
    // The group's explored union, then the cgo_explored rectangles closest to its centroid.
    model::World<T> all;
    Point2d centre{0, 0};
    for (std::size_t i : members) {
      centre.x += tr.pos[i].x / static_cast<double>(members.size());
      centre.y += tr.pos[i].y / static_cast<double>(members.size());
      for (const auto& r : tr.explored[i].explored) (void)model::add_explored(all.explored.view(), to_scalar(r));
    }
    std::vector<std::pair<double, std::size_t>> by_distance;
    for (std::size_t q = 0; q < all.explored.size(); ++q) {
      const TR& r = all.explored[q];
      by_distance.emplace_back(dist_to_rect(centre, Rect2d{to_double(r.lo), to_double(r.hi)}), q);
    }
    std::stable_sort(by_distance.begin(), by_distance.end());
    for (std::size_t q = 0; q < by_distance.size() && static_cast<int>(q) < o.cgo_explored; ++q) {
      (void)gw.explored.push_back(all.explored[by_distance[q].second]);
    }
    milp::Settings<T> st;
    st.max_nodes = o.cgo_nodes;
    st.max_iterations = 5000000;
    st.improve_incumbent = true;  // as in the planner (dives stay off: with the position search
                                  // they cost CGO 3x the time for the same answers)
    auto pv = o.cgo_rows > 0 && o.cgo_rows < kCgoRows
                  ? mem.problem.view(static_cast<milp::Index>(o.cgo_rows), static_cast<milp::Index>(kCgoCols), kCgoNnz)
                  : mem.problem.view();
    TP at[kMaxRobots];
    const double t0 = now_us();
    auto sv = mem.start.view();
    sv.search_evaluations = kCgoSearchEvaluations;
    const auto res = model::solve_group(model::view(gw), pv, mem.workspace.view(), st, mem.paths, at, &sv,
                                        static_cast<std::uint8_t>(o.cgo_hops));
    const double t1 = now_us();
    const std::string e = export_problem(o.export_dir, "step" + std::to_string(step) + "_cgo_group" + std::to_string(g), pv);
    if (!e.empty()) return e;
    GroupSolve gs;
    gs.step = step;
    gs.group = static_cast<int>(g);
    gs.robots = static_cast<int>(members.size());
    gs.status = res.status;
    gs.objective = static_cast<double>(res.objective);
    gs.bound = static_cast<double>(res.bound);
    gs.gap = static_cast<double>(res.gap);
    gs.alpha = res.weights.alpha;
    gs.nodes = res.nodes;
    gs.pivots = res.pivots;
    gs.time_us = t1 - t0;
    gs.rows = res.stats.rows;
    gs.cols = res.stats.cols;
    gs.binaries = res.stats.binaries;
    gs.binaries_naive = res.stats.binaries_naive;
    for (std::size_t i : members) gs.robot_ids.push_back(s.robots[i].id);
    out.solves.push_back(gs);
    rec.plan_us.push_back(t1 - t0);
    if (!milp::has_solution(res.status)) {
      ++rec.unsolved;
      const milp::ProblemSize need =
          model::formulation_size(members.size(), gw.targets.size(), gw.obstacles.size(), gw.explored.size(),
                                  static_cast<std::size_t>(o.cgo_hops));
      out.warnings.push_back("CGO step " + std::to_string(step) + " group " + std::to_string(g) + " (" +
                             std::to_string(members.size()) + " robots): " + milp::to_string(res.status) +
                             (res.status == milp::MilpStatus::CapacityExceeded
                                  ? " (its MILP may need " + std::to_string(need.rows) + " rows, " + std::to_string(need.cols) +
                                        " columns, " + std::to_string(need.nnz) + " nonzeros; CGO holds " +
                                        std::to_string(pv.max_rows()) + ", " + std::to_string(pv.max_cols()) + ", " +
                                        std::to_string(pv.max_nnz()) + ")"
                                  : "") +
                             ": its robots stay where they are");
      continue;  // plan keeps them exactly where they are (not via the scalar type)
    }
    for (std::size_t q = 0; q < members.size(); ++q) plan[members[q]] = to_double(at[q]);
  }
  return "";
}

std::string run_cgo(const Scenario& s, const SimOptions& o, MethodResult& out) {
  Truth tr(s);
  auto mem = std::make_unique<CgoMemory>();
  const std::size_t n = s.robots.size();
  for (int step = 1; step <= o.steps; ++step) {
    const StepMark mark = begin_guarded_step(o, step, out);
    StepRecord rec;
    rec.step = step;
    rec.before = tr.pos;
    for (std::size_t i = 0; i < n; ++i) tr.sense_obstacles(i);
    std::vector<bool> known(s.targets.size(), false);
    for (std::size_t k = 0; k < s.targets.size(); ++k) {
      for (std::size_t i = 0; i < n; ++i) known[k] = known[k] || tr.senses(i, s.targets[k], step);
      rec.known += known[k] ? 1 : 0;
    }
    std::vector<Point2d> plan;
    std::size_t groups = 0;
    const std::string e = cgo_plan(s, tr, step, o, *mem, plan, rec, out, groups);
    if (!e.empty()) return e;
    double period_us = 0;
    for (double t : rec.plan_us) period_us += t;
    out.plan_us.push_back(period_us);
    for (std::size_t i = 0; i < n; ++i) {
      if (!tr.move(i, plan[i])) ++rec.blocked;
      rec.violations += tr.violations(i, rec.before[i]);
      tr.mark_explored(i);
    }
    if (tr.paths_overfull) {
      if (out.steps.empty()) return kPathsOverfull;
      out.partial = true;  // the steps before it stay: the tool writes them, marked partial
      out.stop_reason = kPathsOverfull;
      break;
    }
    rec.after = tr.pos;
    score_step(tr, step, known, rec);
    out.violations += rec.violations;
    out.blocked += rec.blocked;
    if (o.progress) {
      o.progress("cgo step " + std::to_string(step) + "/" + std::to_string(o.steps) + ": covered " + std::to_string(rec.covered) +
                 "/" + std::to_string(rec.known) + ", " + std::to_string(groups) + " group(s), " +
                 std::to_string(static_cast<long long>(out.plan_us.back() / 1000)) + " ms");
    }
    out.steps.push_back(std::move(rec));
    if (stop_after_step(out, mark)) break;
  }
  out.trace_hash = trace_hash(out, 0);
  return "";
}

/// Every input of every planning call, for replay on the MCU (see benchmarks/mcu/bench_planner.cpp).
struct Recording {
  struct Obs {
    ObservationKind kind;
    int id, required;
    double x0, y0, x1, y1;
  };
  struct Call {
    std::size_t robot;
    int step;
    double x, y;
    std::vector<Obs> obs;
    std::vector<std::vector<std::uint8_t>> share, exchange;
    float out_x = 0, out_y = 0;
  };
  std::vector<Call> calls;  // step-major
  int phase = 0;            // 0: share receive, 1: exchange receive
  std::vector<std::size_t> current;  // call index per robot this step
};

std::string write_recording(const Recording& rec, const Scenario& s, Method m, const SimOptions& o) {
  // Every float as a hexadecimal literal of the float the planner saw: bit-exact inputs.
  auto hf = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%af", static_cast<double>(static_cast<float>(v)));
    return std::string(buf);
  };
  std::ofstream f(o.record_file);
  if (!f) return "cannot write " + o.record_file;
  f << "// Generated by eta_sim --scenario " << s.name << " --method " << method_name(m) << " --steps " << o.steps << " --seed " << o.seed
    << " --record: every input of every planning call and the host's output.\n";
  f << "// Regenerate with `make record-m4` after changing the planner; the M4 replay checks the outputs.\n";
  f << "constexpr float kBox[4] = {" << hf(s.box.lo.x) << ", " << hf(s.box.lo.y) << ", " << hf(s.box.hi.x) << ", " << hf(s.box.hi.y) << "};\n";
  f << "constexpr float kTau = " << hf(s.tau) << ";\nconstexpr int kMode = " << static_cast<int>(m) - 1 << ";\nconstexpr int kRounds = "
    << o.rounds << ";\nconstexpr unsigned kNodes = " << o.eta_nodes << ";\n";
  const planner::PlannerSettings ps = planner_settings(s, m, o);
  f << "constexpr int kExploredView = " << static_cast<int>(ps.explored_view) << ";\nconstexpr int kExploredMargin = "
    << static_cast<int>(ps.explored_margin_percent) << ";\nconstexpr int kLocalExplorers = " << static_cast<int>(ps.local_explorers)
    << ";\nconstexpr int kSearchRestarts = " << static_cast<int>(ps.tuning.search_restarts)
    << ";\nconstexpr int kSearchRestartCalls = " << static_cast<int>(ps.tuning.search_restart_calls)
    << ";\nconstexpr unsigned kGrid = " << (ps.explored_view == planner::ExploredView::Reach ? kSimGrid : 0) << ";\n";
  f << "constexpr RecRobot kRobots[] = {\n";
  for (const auto& r : s.robots) f << "  {" << r.id << ", " << hf(r.speed) << ", " << hf(r.sensing) << ", " << hf(r.comm) << "},\n";
  f << "};\n";
  std::vector<Recording::Obs> obs;
  std::vector<std::vector<std::uint8_t>> frames;
  f << "constexpr RecCall kCalls[] = {\n";
  // Replay order: robot by robot, each robot's steps in order.
  for (std::size_t robot = 0; robot < s.robots.size(); ++robot) {
    for (const auto& c : rec.calls) {
      if (c.robot != robot) continue;
      f << "  {" << c.robot << ", " << c.step << ", " << hf(c.x) << ", " << hf(c.y) << ", " << obs.size() << ", " << c.obs.size() << ", "
        << frames.size() << ", " << c.share.size() << ", " << frames.size() + c.share.size() << ", " << c.exchange.size() << ", ";
      f << hf(static_cast<double>(c.out_x)) << ", " << hf(static_cast<double>(c.out_y)) << "},\n";
      obs.insert(obs.end(), c.obs.begin(), c.obs.end());
      frames.insert(frames.end(), c.share.begin(), c.share.end());
      frames.insert(frames.end(), c.exchange.begin(), c.exchange.end());
    }
  }
  f << "};\nconstexpr RecObs kObs[] = {\n";
  for (const auto& x : obs) {
    f << "  {" << static_cast<int>(x.kind) << ", " << x.id << ", " << x.required << ", " << hf(x.x0) << ", " << hf(x.y0) << ", " << hf(x.x1) << ", " << hf(x.y1) << "},\n";
  }
  if (obs.empty()) f << "  {0, 0, 0, 0.0f, 0.0f, 0.0f, 0.0f},\n";
  f << "};\nconstexpr RecFrame kFrames[] = {\n";
  std::size_t at = 0;
  for (const auto& fr : frames) {
    f << "  {" << at << ", " << fr.size() << "},\n";
    at += fr.size();
  }
  f << "};\nconstexpr unsigned char kBytes[] = {\n";
  std::size_t col = 0;
  for (const auto& fr : frames) {
    for (std::uint8_t b : fr) {
      f << static_cast<int>(b) << ",";
      if (++col % 32 == 0) f << "\n";
    }
  }
  f << "0};\n";
  return "";
}

/// One ETA run: every robot's planner on the simulated medium, period by period (start(), then
/// per step: begin_step(), share, plan, the exchange rounds, move_and_score(); finish()).
/// Robot: planner::PlannerCore in this process (sharing one Memory), or RemoteRobot (made by
/// `remote`; Memory then goes unused).
template <typename Memory, typename Robot = planner::PlannerCore>
class EtaRun {
  static constexpr bool kLocal = std::is_same_v<Robot, planner::PlannerCore>;

 public:
  EtaRun(const Scenario& s, Method m, const SimOptions& o, MethodResult& out, const RemoteFactory* remote = nullptr)
      : s_(s), method_(m), o_(o), out_(out), tr_(s), n_(s.robots.size()), mem_(kLocal ? std::make_unique<Memory>() : nullptr),
        medium_(n_, o.seed, o.loss, s.box, attack_of(o)), ps_(planner_settings(s, m, o)), name_(method_name(m)),
        down_(n_, false), remote_(remote) {}

  std::string run() {
    std::string e = start();
    for (int step = 1; step <= o_.steps && e.empty(); ++step) {
      const StepMark mark = begin_guarded_step(o_, step, out_);
      rec_ = StepRecord{};
      rec_.step = step;
      e = begin_step();
      if (e.empty()) share_phase();
      if (e.empty()) e = plan_phase();
      if (e.empty()) exchange_rounds();
      if (e.empty()) move_and_score();
      if (e.empty() && tr_.paths_overfull) {
        e = kPathsOverfull;
        out_.steps.pop_back();  // its robots held: not a step of the plan
      }
      if (e.empty() && stop_after_step(out_, mark)) break;
    }
    if (!e.empty()) {
      if (out_.steps.empty()) return e;
      out_.partial = true;  // what was run stays: the tool writes it, marked partial
      out_.stop_reason = e;
    }
    finish();
    return recording_ && !out_.partial ? write_recording(tape_, s_, method_, o_) : "";  // no recording of a partial run
  }

 private:
  /// The planners (one memory, used one call at a time), and the recording tap.
  std::string start() {
    for (std::size_t i = 0; i < n_; ++i) {
      if constexpr (kLocal) {
        planner::PlannerMemory m = mem_->view();
        grids_.push_back(std::make_unique<model::ExploredGrid<Scalar, kSimGrid>>());
        m.grid = grids_.back()->view();  // a robot's explored grid is its own (knowledge, not scratch)
        robots_.push_back(std::make_unique<planner::PlannerCore>(m));
      } else {
        robots_.push_back((*remote_)(i));
      }
      if (robots_.back()->init(medium_.radio(i), ps_) != Status::Ok) return "planner init failed";
    }
    recording_ = !o_.record_file.empty();
    if (recording_) {
      tape_.current.assign(n_, 0);
      medium_.tap = [this](std::size_t robot, const std::uint8_t* fr, std::size_t len) {
        auto& c = tape_.calls[tape_.current[robot]];
        (tape_.phase == 0 ? c.share : c.exchange).emplace_back(fr, fr + len);
      };
    }
    return "";
  }

  static Attack attack_of(const SimOptions& o) {
    Attack a = o.attack;
    a.authenticated = o.authenticate;
    return a;
  }

  /// Drains robot i's radio; attacker frames waiting first are read alone and what the planner
  /// accepted of them is counted.
  void receive(std::size_t i) {
    if (medium_.attack_waiting(i)) out_.attack_accepted += robots_[i]->receive();
    (void)robots_[i]->receive();  // frames accepted (counted in the telemetry)
  }

  bool has_fault(std::size_t i, Fault::Kind k, int step) const {
    for (const Fault& f : o_.faults) {
      if (f.robot == s_.robots[i].id && f.kind == k && (k == Fault::Skew || (k == Fault::Restart ? step == f.step : step >= f.step))) {
        return true;
      }
    }
    return false;
  }

  /// Faults of this step, then each robot senses and begins its planning period.
  std::string begin_step() {
    const int step = rec_.step;
    rec_.before = tr_.pos;
    medium_.set_step(step);
    for (std::size_t i = 0; i < n_; ++i) {
      down_[i] = has_fault(i, Fault::Crash, step);
      medium_.mute(i, has_fault(i, Fault::Silent, step) || down_[i]);
      if (has_fault(i, Fault::Restart, step)) {
        add_telemetry(robots_[i]->telemetry());
        if (robots_[i]->init(medium_.radio(i), ps_) != Status::Ok) return "restart failed";
      }
    }
    known_.assign(s_.targets.size(), false);
    tape_.phase = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& r = s_.robots[i];
      if (recording_) {
        tape_.current[i] = tape_.calls.size();
        tape_.calls.push_back(Recording::Call{i, step, tr_.pos[i].x, tr_.pos[i].y, {}, {}, {}});
      }
      auto record_obs = [this, i](ObservationKind kind, int id, int req, double x0, double y0, double x1, double y1) {
        if (recording_) tape_.calls[tape_.current[i]].obs.push_back(Recording::Obs{kind, id, req, x0, y0, x1, y1});
      };
      medium_.place(i, r.id, tr_.pos[i], r.comm);
      if (down_[i]) continue;  // crashed: no sensing, no planning, no radio
      const auto round = static_cast<std::uint16_t>(step + (has_fault(i, Fault::Skew, step) ? 1 : 0));
      const std::string e =
          begin_robot_period(tr_, i, step, round, *robots_[i], known_, recording_ ? ObservationHook(record_obs) : nullptr);
      if (!e.empty()) return e;
    }
    for (std::size_t k = 0; k < s_.targets.size(); ++k) rec_.known += known_[k] ? 1 : 0;
    spent_.assign(n_, 0.0);
    return o_.cgo_reference ? cgo_reference() : "";
  }

  /// SimOptions::cgo_reference: CGO on this period's world (its solves and warnings kept apart).
  std::string cgo_reference() {
    if (!cgo_mem_) cgo_mem_ = std::make_unique<CgoMemory>();
    std::vector<Point2d> plan;
    StepRecord scratch;
    MethodResult aside;
    std::size_t groups = 0;
    SimOptions quiet = o_;
    quiet.export_dir.clear();  // the reference's MILPs are not the run's
    const std::string e = cgo_plan(s_, tr_, rec_.step, quiet, *cgo_mem_, plan, scratch, aside, groups);
    if (!e.empty()) return e;
    std::int64_t objective = 0;
    int connected = 0;
    if (team_objective(tr_, rec_.step, known_, plan, &objective, &connected)) rec_.cgo_objective = objective;
    return "";
  }

  /// Every phase's result is checked: one that is not Ok is a warning line (a refused frame, a
  /// local world refused, a problem that did not fit even cut down).
  void phase(std::size_t i, const char* what, Status st) {
    if (st != Status::Ok) {
      out_.warnings.push_back(name_ + " step " + std::to_string(rec_.step) + " robot " + std::to_string(s_.robots[i].id) + " " +
                              what + ": " + to_string(st));
    }
  }

  /// After plan() (round 0) or update() (round r): the solve it ran, if it ran one, as a row of
  /// out.solves; one without an answer is counted and warned about.
  void record_solve(std::size_t i, int round, std::uint32_t solves_before, std::uint32_t failed_before, double us) {
    const planner::Telemetry& t = robots_[i]->telemetry();
    if (t.solves == solves_before) return;
    const auto& info = robots_[i]->info();
    GroupSolve gs;
    gs.step = rec_.step;
    gs.group = s_.robots[i].id;
    gs.round = round;
    gs.robots = info.local_robots;
    gs.status = info.status;
    gs.nodes = info.nodes;
    gs.pivots = info.pivots;
    gs.objective = static_cast<double>(info.objective);
    gs.bound = static_cast<double>(info.bound);
    gs.gap = std::fabs(gs.objective - gs.bound);  // inf (JSON null) without an incumbent
    gs.alpha = info.weights.alpha;
    gs.rows = info.stats.rows;
    gs.cols = info.stats.cols;
    gs.binaries = info.stats.binaries;
    gs.binaries_naive = info.stats.binaries_naive;
    gs.time_us = us;
    gs.robot_ids.push_back(s_.robots[i].id);
    out_.solves.push_back(gs);
    const std::uint32_t failed = solves_without_answer(t) - failed_before;
    if (failed > 0) {
      rec_.unsolved += static_cast<int>(failed);
      out_.warnings.push_back(name_ + " step " + std::to_string(rec_.step) + " robot " + std::to_string(s_.robots[i].id) +
                              (round == 0 ? " plan" : " update round " + std::to_string(round)) + ": " + std::to_string(failed) +
                              " solve(s) without an answer (last: " + milp::to_string(info.status) +
                              (info.status == milp::MilpStatus::InvalidInput ? std::string(", world ") + model::to_string(info.world) : "") +
                              (round == 0 ? "): it stays where it is" : "): it keeps its plan"));
    }
  }

  /// A planner call whose solves are recorded and whose time counts for the robot.
  template <typename Call>
  void timed(std::size_t i, int round, const char* what, Call call) {
    const std::uint32_t solves0 = robots_[i]->telemetry().solves, failed0 = solves_without_answer(robots_[i]->telemetry());
    const double t0 = now_us();
    phase(i, what, call());
    const double t1 = now_us();
    spent_[i] += t1 - t0;
    record_solve(i, round, solves0, failed0, t1 - t0);
  }

  void share_phase() {
    for (std::size_t i = 0; i < n_; ++i) {
      if (!down_[i]) phase(i, "share", robots_[i]->share());
    }
    medium_.advance();
  }

  std::string plan_phase() {
    for (std::size_t i = 0; i < n_; ++i) {
      if (down_[i]) continue;
      receive(i);
      timed(i, 0, "plan", [&] { return robots_[i]->plan(); });
      if constexpr (kLocal) {
        const std::string e = export_problem(
            o_.export_dir, "step" + std::to_string(rec_.step) + "_" + name_ + "_robot" + std::to_string(s_.robots[i].id), mem_->problem.view());
        if (!e.empty()) return e;
      }
    }
    return "";
  }

  /// The team's objective of where every robot plans to go now (crashed robots: where they are).
  void record_round_objective() {
    std::vector<Point2d> at(n_);
    for (std::size_t i = 0; i < n_; ++i) at[i] = down_[i] ? tr_.pos[i] : to_double(robots_[i]->next_position());
    std::int64_t objective = 0;
    int connected = 0;
    if (team_objective(tr_, rec_.step, known_, at, &objective, &connected)) rec_.round_objective.push_back(objective);
  }

  void exchange_rounds() {
    tape_.phase = 1;
    record_round_objective();
    for (int rnd = 0; rnd < o_.rounds; ++rnd) {
      for (std::size_t i = 0; i < n_; ++i) {
        if (!down_[i]) phase(i, "exchange", robots_[i]->exchange());
      }
      medium_.advance();
      for (std::size_t i = 0; i < n_; ++i) {
        if (down_[i]) continue;
        receive(i);
        timed(i, rnd + 1, "update", [&] { return robots_[i]->update(); });
      }
      record_round_objective();
    }
  }

  /// Claims, every robot's move along its true path, the invariants and the step's metrics.
  void move_and_score() {
    std::map<int, int> claimers;
    for (std::size_t i = 0; i < n_; ++i) {
      if (down_[i]) continue;
      for (std::uint8_t id : robots_[i]->claims()) ++claimers[id];
    }
    rec_.conflicts = claim_conflicts(s_, claimers);
    for (std::size_t i = 0; i < n_; ++i) {
      if (recording_) {
        tape_.calls[tape_.current[i]].out_x = static_cast<float>(robots_[i]->next_position().x);
        tape_.calls[tape_.current[i]].out_y = static_cast<float>(robots_[i]->next_position().y);
      }
      const Point2d plan = down_[i] ? tr_.pos[i] : to_double(robots_[i]->next_position());
      if (!tr_.move(i, plan)) ++rec_.blocked;
      rec_.violations += tr_.violations(i, rec_.before[i]);
      tr_.mark_explored(i);
      rec_.plan_us.push_back(spent_[i]);
      out_.plan_us.push_back(spent_[i]);
    }
    rec_.after = tr_.pos;
    score_step(tr_, rec_.step, known_, rec_);
    out_.violations += rec_.violations;
    out_.conflicts += rec_.conflicts;
    out_.blocked += rec_.blocked;
    if (o_.progress) {
      o_.progress(name_ + " step " + std::to_string(rec_.step) + "/" + std::to_string(o_.steps) + ": covered " +
                  std::to_string(rec_.covered) + "/" + std::to_string(rec_.known) + ", plan median " +
                  std::to_string(static_cast<long long>(median(rec_.plan_us) / 1000)) + " ms");
    }
    out_.steps.push_back(std::move(rec_));
  }

  /// A planner's counters into the method's totals (at the end, and before a restart clears them).
  void add_telemetry(const planner::Telemetry& t) {
    for (std::size_t d = 0; d < static_cast<std::size_t>(wire::Drop::kCount); ++d) out_.frames_dropped[d] += t.dropped[d];
    out_.shrinks += t.shrinks;
    out_.factorizations += t.factorizations;
    out_.forced_factorizations += t.forced_factorizations;
    out_.factor_peak = std::max<std::uint64_t>(out_.factor_peak, t.factor_peak);
    out_.overflow += t.overflow;
  }

  /// Link statistics and every planner's telemetry; the trace hash.
  void finish() {
    out_.link_total = medium_.total();
    out_.links = medium_.links();
    const auto periods = static_cast<double>(n_ * std::max<std::size_t>(1, out_.steps.size()));  // the steps run
    out_.frames_per_robot_period = static_cast<double>(medium_.frames_sent()) / periods;
    out_.bytes_per_robot_period = static_cast<double>(medium_.bytes_sent()) / periods;
    out_.max_frame_bytes = medium_.max_frame();
    for (const auto& r : robots_) {
      const planner::Telemetry& t = r->telemetry();
      out_.robot_frames_sent.push_back(t.frames_sent);
      out_.robot_frames_received.push_back(t.frames_received);
      add_telemetry(t);
    }
    out_.attack_injected = medium_.frames_injected();
    out_.trace_hash = trace_hash(out_, medium_.hash());
  }

  const Scenario& s_;
  const Method method_;
  const SimOptions& o_;
  MethodResult& out_;
  Truth tr_;
  const std::size_t n_;
  std::unique_ptr<Memory> mem_;
  std::vector<std::unique_ptr<model::ExploredGrid<Scalar, kSimGrid>>> grids_;  ///< one per robot (ExploredView::Reach)
  std::vector<std::unique_ptr<Robot>> robots_;
  Medium medium_;
  const planner::PlannerSettings ps_;
  const std::string name_;
  Recording tape_;
  bool recording_ = false;
  std::vector<bool> down_;   ///< crashed this step
  StepRecord rec_;           ///< the step being run
  std::vector<bool> known_;  ///< targets some robot senses this step
  std::vector<double> spent_;  ///< each robot's planning time this step [us]
  const RemoteFactory* remote_;
  std::unique_ptr<CgoMemory> cgo_mem_;  ///< cgo_reference only
};

template <typename Memory>
std::string run_eta(const Scenario& s, Method m, const SimOptions& o, MethodResult& out) {
  return EtaRun<Memory>(s, m, o, out).run();
}

}  // namespace

std::uint64_t trace_hash(const MethodResult& r, std::uint64_t medium_hash) {
  detail::Fnv1a64 h;
  for (const auto& st : r.steps) {
    for (const auto& p : st.after) {
      h.bytes(&p.x, sizeof p.x);
      h.bytes(&p.y, sizeof p.y);
    }
    h.bytes(&st.covered, sizeof st.covered);
  }
  h.bytes(&medium_hash, sizeof medium_hash);
  return h.value;
}

std::string parse_auth_key(const std::string& hex, wire::AuthKey& out) {
  if (hex.size() != 2 * wire::kAuthKeyBytes) return "--auth-key needs 32 hex digits (128 bits)";
  for (std::size_t i = 0; i < wire::kAuthKeyBytes; ++i) {
    unsigned v = 0;
    for (std::size_t d = 0; d < 2; ++d) {
      const char c = hex[2 * i + d];
      const int x = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
      if (x < 0) return "--auth-key needs 32 hex digits (128 bits)";
      v = v * 16 + static_cast<unsigned>(x);
    }
    out.bytes[i] = static_cast<std::uint8_t>(v);
  }
  return "";
}

wire::AuthKey simulation_key(std::uint64_t seed) {
  wire::AuthKey k;
  for (std::size_t i = 0; i < wire::kAuthKeyBytes; ++i) {
    k.bytes[i] = static_cast<std::uint8_t>(uniform(seed, 0xA117u, i, 0, 0) * 256.0);
  }
  return k;
}

std::string parse_fault(const std::string& spec, Fault& out) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return "bad fault '" + spec + "' (expected KIND:ID@STEP or skew:ID)";
  const std::string kind = spec.substr(0, colon), rest = spec.substr(colon + 1);
  Fault f;
  if (kind == "crash") f.kind = Fault::Crash;
  else if (kind == "restart") f.kind = Fault::Restart;
  else if (kind == "silent") f.kind = Fault::Silent;
  else if (kind == "skew") f.kind = Fault::Skew;
  else return "unknown fault '" + kind + "' (crash, restart, silent, skew)";
  const auto at = rest.find('@');
  char* end = nullptr;
  const std::string id = rest.substr(0, at);
  const long v = std::strtol(id.c_str(), &end, 10);
  if (id.empty() || *end != '\0' || v < 0 || v > 65534) return "fault: bad robot id in '" + spec + "'";
  f.robot = static_cast<std::uint16_t>(v);
  if (f.kind != Fault::Skew) {
    if (at == std::string::npos) return "fault: expected " + kind + ":ID@STEP";
    const std::string st = rest.substr(at + 1);
    const long step = std::strtol(st.c_str(), &end, 10);
    if (st.empty() || *end != '\0' || step < 1) return "fault: bad step in '" + spec + "'";
    f.step = static_cast<int>(step);
  } else if (at != std::string::npos) {
    return "fault: skew takes no step (skew:ID)";
  }
  out = f;
  return "";
}

const char* method_name(Method m) {
  switch (m) {
    case Method::Cgo: return "cgo";
    case Method::Int: return "int";
    case Method::Dir: return "dir";
    case Method::IntDir: return "intdir";
    case Method::IntDirTgt: return "intdirtgt";
  }
  return "unknown";
}

bool parse_method(const std::string& s, Method& m) {
  for (Method c : {Method::Cgo, Method::Int, Method::Dir, Method::IntDir, Method::IntDirTgt}) {
    if (s == method_name(c)) {
      m = c;
      return true;
    }
  }
  return false;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string run_method(const Scenario& s, Method m, const SimOptions& o, MethodResult& out) {
  out = MethodResult{};
  out.method = m;
  const std::string cap = check_capacity(s);
  if (!cap.empty()) return cap;
  if (o.steps < 1 || o.rounds < 1 || o.rounds > 255) return "steps and rounds must be >= 1 (rounds <= 255)";
  if (m == Method::Cgo) return run_cgo(s, o, out);
  return run_eta<RobotMemory>(s, m, o, out);
}

std::string run_method_remote(const Scenario& s, Method m, const SimOptions& o, const RemoteFactory& make,
                              MethodResult& out) {
  out = MethodResult{};
  out.method = m;
  const std::string cap = check_capacity(s);
  if (!cap.empty()) return cap;
  if (m == Method::Cgo) return "CGO is centralized: it has no robot planners to run remotely";
  if (o.steps < 1 || o.rounds < 1 || o.rounds > 255) return "steps and rounds must be >= 1 (rounds <= 255)";
  if (!o.export_dir.empty() || !o.record_file.empty()) return "--export-milp and --record need the planners in this process";
  try {
    return EtaRun<RobotMemory, RemoteRobot>(s, m, o, out, &make).run();
  } catch (const RemoteFault& f) {
    return f.what();
  }
}

}  // namespace eta::sim
