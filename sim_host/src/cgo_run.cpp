// The CGO method: one MILP per communication group of the team, solved centrally each period.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "eta/model/explored.hpp"
#include "eta/model/geometry.hpp"
#include "sim_internal.hpp"

namespace eta::sim::internal {
namespace {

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

/// Group `members`' united knowledge at `step`: its robots, the targets any of them senses and
/// the obstacles any knows (of more than one MILP holds, the nearest: counted in
/// out.cgo_*_left_out), and the cgo_explored rectangles of their explored union closest to the
/// group's centroid.
model::World<T> group_world(const Scenario& s, const Truth& tr, int step, const SimOptions& o,
                            const std::vector<std::size_t>& members, MethodResult& out) {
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
  if (o.preset == Preset::NewGround) {  // the planner's new-ground E over the group's united memory
    auto memory = std::make_unique<model::ExploredGrid<T, kSimGrid>>();
    const model::GridView<T> united = unite_sensed(tr, members, *memory);
    model::Frontier<T> got[model::kFrontiersPerRobot * kMaxRobots];
    const std::size_t n = model::choose_frontiers(united, model::view(gw), Span<const model::Disc<T>>(),
                                                  planner::PlannerSettings{}.frontiers, got, model::kFrontiersPerRobot * kMaxRobots);
    for (std::size_t q = 0; q < n; ++q) (void)gw.frontiers.push_back(got[q]);
    return gw;
  }
  for (std::size_t q = 0; q < by_distance.size() && static_cast<int>(q) < o.cgo_explored; ++q) {
    (void)gw.explored.push_back(all.explored[by_distance[q].second]);
  }
  return gw;
}

/// The record of group g's solve.
GroupSolve group_solve(const Scenario& s, int step, std::size_t g, const std::vector<std::size_t>& members,
                       const model::GroupResult<T>& res, double us) {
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
  gs.time_us = us;
  gs.rows = res.stats.rows;
  gs.cols = res.stats.cols;
  gs.binaries = res.stats.binaries;
  gs.binaries_naive = res.stats.binaries_naive;
  for (std::size_t i : members) gs.robot_ids.push_back(s.robots[i].id);
  return gs;
}

/// The warning for a group without an answer (its robots stay where they are).
std::string unsolved_warning(int step, std::size_t g, std::size_t robots, const model::World<T>& gw, milp::MilpStatus status,
                             const milp::ProblemView<T>& pv, const SimOptions& o) {
  const milp::ProblemSize need = model::formulation_size(robots, gw.targets.size(), gw.obstacles.size(), gw.explored.size(),
                                                         static_cast<std::size_t>(o.cgo_hops), gw.frontiers.size());
  return "CGO step " + std::to_string(step) + " group " + std::to_string(g) + " (" + std::to_string(robots) +
         " robots): " + milp::to_string(status) +
         (status == milp::MilpStatus::CapacityExceeded
              ? " (its MILP may need " + std::to_string(need.rows) + " rows, " + std::to_string(need.cols) + " columns, " +
                    std::to_string(need.nnz) + " nonzeros; CGO holds " + std::to_string(pv.max_rows()) + ", " +
                    std::to_string(pv.max_cols()) + ", " + std::to_string(pv.max_nnz()) + ")"
              : "") +
         ": its robots stay where they are";
}

}  // namespace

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
    const std::vector<std::size_t>& members = parts[g];
    const model::World<T> gw = group_world(s, tr, step, o, members, out);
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
    out.solves.push_back(group_solve(s, step, g, members, res, t1 - t0));
    rec.plan_us.push_back(t1 - t0);
    if (!milp::has_solution(res.status)) {
      ++rec.unsolved;
      out.warnings.push_back(unsolved_warning(step, g, members.size(), gw, res.status, pv, o));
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

}  // namespace eta::sim::internal
