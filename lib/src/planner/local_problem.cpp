// The local problem: the local world (self and neighbours, the closest targets and explored
// rectangles, the obstacles), its MILP solved within the capacity (shrinking the view when it does
// not fit), candidates scored and checked for reachability.
#include "planner_internal.hpp"

#include "eta/model/geometry.hpp"

namespace eta::planner {
using namespace internal;

bool PlannerCore::build_local(model::World<T, kMaxLocalRobots>& out, bool fixed, bool claims, std::size_t robots,
                              std::size_t targets, std::size_t explored, std::size_t frontiers) noexcept {
  out = model::World<T, kMaxLocalRobots>{};
  out.box = box_;
  out.tau = tau_;
  add_local_robots(out, fixed, robots);
  const bool cut = add_local_targets(out, claims, targets);
  add_local_obstacles(out);
  add_local_explored(out, explored);
  out.explorers = settings_.local_explorers;
  if (settings_.exploration == Exploration::NewGround) add_local_frontiers(out, frontiers);
  return cut;
}

void PlannerCore::add_local_frontiers(model::World<T, kMaxLocalRobots>& out, std::size_t most) noexcept {
  // Peers heard this period that are not in the local world claim the ground at their intentions.
  model::Disc<T> claimed[kMaxRobots];
  std::size_t nc = 0;
  for (const Peer& p : peers_) {
    if (!p.used || !p.heard.intention || nc >= kMaxRobots) continue;
    bool local = false;
    for (const model::Robot<T>& r : out.robots) local = local || r.id == p.id;
    if (!local) claimed[nc++] = model::Disc<T>{p.intention, p.state.sensing};
  }
  model::Frontier<T> got[model::kFrontiersPerRobot * kMaxLocalRobots];
  const std::size_t n = model::choose_frontiers(mem_.grid, model::view(out), Span<const model::Disc<T>>(claimed, nc),
                                                settings_.frontiers, got, model::kFrontiersPerRobot * kMaxLocalRobots);
  // Self's (robot 0) first, then the neighbours' in id order; only the explorers' (local_explorers:
  // every robot still claims its best ground, so self's frontiers avoid what the others go for).
  const std::size_t explorers = model::view(out).explorer_count();
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t q = 0; q < n && out.frontiers.size() < most; ++q) {
      if ((got[q].robot == 0) == (pass == 0) && got[q].robot < explorers) (void)out.frontiers.push_back(got[q]);
    }
  }
}

void PlannerCore::add_local_robots(model::World<T, kMaxLocalRobots>& out, bool fixed, std::size_t robots) noexcept {
  (void)out.robots.push_back(self_);
  for (std::size_t k = 0; k + 1 < robots && k < nbr_count_; ++k) {
    const Peer* p = &peers_[nbr_idx_[k]];
    model::Robot<T> r = p->state;
    if (fixed) {
      if (p->heard.intention) r.pos = p->intention;
      r.speed = 0;
    }
    bool inside = !box_.contains(r.pos);
    for (const Rect<T>& o : obstacles_) {
      const Rect<T> core{{o.lo.x + kTrimDepth, o.lo.y + kTrimDepth}, {o.hi.x - kTrimDepth, o.hi.y - kTrimDepth}};
      inside = inside || core.interior_contains(r.pos);
    }
    if (inside) continue;  // a report inconsistent with what self knows: leave that neighbour out
    (void)out.robots.push_back(r);
  }
}

std::uint32_t PlannerCore::claims_on(std::uint8_t id, bool lower) const noexcept {
  const bool every_peer = !lower || settings_.claims == Claims::Heard;
  std::uint32_t n = 0;
  for (std::size_t k = 0; k < (every_peer ? kMaxRobots : std::size_t{nbr_count_}); ++k) {
    const Peer& p = every_peer ? peers_[k] : peers_[nbr_idx_[k]];
    if (!p.used || !p.heard.claims || (lower ? p.id > self_.id : p.id < self_.id)) continue;
    for (std::size_t c = 0; c < p.claim_count; ++c) n += p.claims[c] == id ? 1u : 0u;
  }
  return n;
}

bool PlannerCore::add_local_targets(model::World<T, kMaxLocalRobots>& out, bool claims, std::size_t targets) noexcept {
  // Fresh targets, closest first; with claims, what higher-priority peers (lower ids) claim is
  // subtracted from the requirement and fully claimed targets are left out: the selected
  // neighbours' claims, or with Claims::Heard every peer's (a claim is broadcast, and a robot
  // outside the k closest that claims a target still stands on it; measured: four robots at one
  // target).
  std::uint8_t order[kMaxTargets];
  std::size_t n = 0;
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    if (targets_[i].round != round_) continue;
    std::size_t at = n;
    const T d = dist2(self_.pos, targets_[i].target.pos);
    while (at > 0 && dist2(self_.pos, targets_[order[at - 1]].target.pos) > d) --at;
    for (std::size_t k = n; k > at; --k) order[k] = order[k - 1];
    order[at] = static_cast<std::uint8_t>(i);
    ++n;
  }
  bool cut = false;
  for (std::size_t q = 0; q < n && out.targets.size() < targets; ++q) {
    model::Target<T> t = targets_[order[q]].target;
    if (claims) {
      const std::uint32_t claimed = claims_on(t.id, true);
      cut = cut || claimed > 0;
      if (claimed >= t.required) continue;
      t.required = static_cast<std::uint8_t>(t.required - claimed);
    }
    (void)out.targets.push_back(t);
  }
  return cut;
}

void PlannerCore::add_local_obstacles(model::World<T, kMaxLocalRobots>& out) noexcept {
  // Obstacles known from neighbours are grown by the wire's rounding (< 1 cm): a robot that
  // stopped right at an obstacle it did not know may lie just inside such a copy. Such a copy
  // is trimmed back to the robot (it stands outside the true obstacle); deeper is a real
  // inconsistency, and the world is refused.
  for (Rect<T> o : obstacles_) {
    for (const model::Robot<T>& r : out.robots) {
      if (!o.interior_contains(r.pos)) continue;
      const T d[4] = {r.pos.x - o.lo.x, o.hi.x - r.pos.x, r.pos.y - o.lo.y, o.hi.y - r.pos.y};
      int side = 0;
      for (int q = 1; q < 4; ++q) side = d[q] < d[side] ? q : side;
      if (d[side] > kTrimDepth) continue;
      if (side == 0) o.lo.x = r.pos.x;
      if (side == 1) o.hi.x = r.pos.x;
      if (side == 2) o.lo.y = r.pos.y;
      if (side == 3) o.hi.y = r.pos.y;
    }
    if (o.lo.x < o.hi.x && o.lo.y < o.hi.y) (void)out.obstacles.push_back(o);
  }
}

void PlannerCore::add_local_explored(model::World<T, kMaxLocalRobots>& out, std::size_t explored) noexcept {
  // Explored rectangles (ExploredView), grown by the margin.
  Rect<T> pieces[kMaxExplored];
  std::size_t got = 0;
  if (settings_.explored_view == ExploredView::Reach) {
    const T reach = self_.speed * tau_;
    const Rect<T> window{{self_.pos.x - reach, self_.pos.y - reach}, {self_.pos.x + reach, self_.pos.y + reach}};
    got = model::grid_extract(mem_.grid, window, explored, pieces);
  } else {  // the stored rectangles closest to self first
    bool taken[kMaxExplored] = {};
    while (got < explored) {
      std::size_t best = kMaxExplored;
      for (std::size_t i = 0; i < explored_.size(); ++i) {
        if (!taken[i] && (best == kMaxExplored || dist2(self_.pos, explored_[i]) < dist2(self_.pos, explored_[best]))) best = i;
      }
      if (best == kMaxExplored) break;
      taken[best] = true;
      pieces[got++] = explored_[best];
    }
  }
  const T grow = self_.sensing * T(0.70710678) * static_cast<T>(settings_.explored_margin_percent) / T(100);
  for (std::size_t q = 0; q < got; ++q) {
    const Rect<T>& e = pieces[q];
    (void)out.explored.push_back(Rect<T>{{e.lo.x - grow, e.lo.y - grow}, {e.hi.x + grow, e.hi.y + grow}});
  }
}

namespace {
/// solve_local_world()'s body, inlined into build_and_solve_local() so that a planner phase's
/// stack has no frame more for it (the M4 stack bound).
__attribute__((always_inline)) inline milp::Result<T> solve_world(const model::WorldView<T>& w, const PlannerSettings& settings,
                                                                   milp::Settings<T>& solver, std::uint32_t scoring_budget,
                                                                   PlannerMemory& mem, LocalSolve& out) noexcept {
  out.scorings = 0;
  out.built = model::build_formulation(w, settings.weights, mem.problem, out.formulation, settings.max_hops);
  if (out.built != Status::Ok) return milp::Result<T>{};
  // Start incumbent: everybody where they are now (fixed robots: at their intentions); the
  // heuristic completes the LP's positions at nodes.
  Point<T> here[kMaxLocalRobots];
  const std::size_t n = w.robots.size() < kMaxLocalRobots ? w.robots.size() : kMaxLocalRobots;
  for (std::size_t i = 0; i < n; ++i) here[i] = w.robots[i].pos;
  const PlannerTuning& tuning = settings.tuning;
  mem.start.search_evaluations = tuning.search_evaluations;
  mem.start.search_restarts = tuning.search_restarts;
  mem.start.search_stall = tuning.search_stall;
  mem.start.restart_calls = tuning.search_restart_calls == kEveryCall ? 0xFFFFFFFFu : tuning.search_restart_calls;
  const bool indexed = model::index_columns(mem.problem, out.formulation, w, mem.start);
  mem.start.scoring_budget = scoring_budget;
  solver.initial_solution = nullptr;
  solver.heuristic = nullptr;
  solver.heuristic_ctx = nullptr;
  if (indexed) {
    if (model::start_solution(mem.start, Span<const Point<T>>(here, n), mem.start.x)) solver.initial_solution = mem.start.x;
    solver.heuristic = &model::complete_lp_positions<T>;
    solver.heuristic_ctx = &mem.start;
  }
  mem.start.scorings = 0;  // index_columns() resets it; not indexed: no heuristic call adds to it
  // The result is built in the caller's storage (no copy on this frame: the M4 stack bound); the
  // scorings are read when the solve has returned, by this guard's destructor.
  struct ReadScorings {
    const model::StartView<T>& start;
    std::uint32_t& to;
    ~ReadScorings() { to = start.scorings; }
  } read_scorings{mem.start, out.scorings};
  return milp::solve(mem.problem, mem.workspace, solver);
}
}  // namespace

milp::Result<T> solve_local_world(const model::WorldView<T>& w, const PlannerSettings& settings, milp::Settings<T>& solver,
                                  std::uint32_t scoring_budget, PlannerMemory& mem, LocalSolve& out) noexcept {
  return solve_world(w, settings, solver, scoring_budget, mem, out);
}

void PlannerCore::count_solve(const milp::Result<T>& r) noexcept {
  tel_.nodes_total += r.nodes;
  tel_.pivots_total += r.iterations;
  tel_.nodes_max = detail::max_of(tel_.nodes_max, r.nodes);
  tel_.pivots_max = detail::max_of(tel_.pivots_max, r.iterations);
  tel_.factorizations += r.refactorizations;
  tel_.forced_factorizations += r.forced_refactorizations;
  tel_.factor_peak = detail::max_of(tel_.factor_peak, r.factor_nnz_max);
  info_.nodes += r.nodes;
  info_.pivots += r.iterations;
}

milp::MilpStatus PlannerCore::solve_local(bool fixed, bool claims) noexcept {
  const milp::MilpStatus st = build_and_solve_local(fixed, claims);
  ++tel_.solves;
  ++tel_.status[static_cast<std::size_t>(st)];
  info_.status = st;
  return st;
}

milp::MilpStatus PlannerCore::build_and_solve_local(bool fixed, bool claims) noexcept {
  std::size_t robots = std::size_t{nbr_count_} + 1;
  std::size_t targets = settings_.local_targets;
  std::size_t explored = settings_.local_explored;
  std::size_t frontiers = kAllFrontiers;
  bool rebuild = true;  // false: the last shrink dropped the world's last explored rectangle or frontier
  for (std::size_t i = 0; i < kMaxLocalRobots; ++i) sol_[i] = Point<T>{};
  for (;;) {
    if (rebuild) (void)build_local(local_, fixed, claims, robots, targets, explored, frontiers);
    rebuild = true;
    for (std::size_t i = 0; i < local_.robots.size(); ++i) sol_[i] = local_.robots[i].pos;
    const std::uint32_t scorings = settings_.budget.scorings;
    const std::uint32_t scoring_budget = scorings == 0 ? model::kNoScoringLimit
                                         : info_.period_scorings < scorings ? scorings - info_.period_scorings : 0u;
    LocalSolve ls;
    milp::Settings<T> solver = budgeted_solver_settings();
    const milp::Result<T> r = solve_world(model::view(local_), settings_, solver, scoring_budget, mem_, ls);
    const model::Formulation& f = ls.formulation;
    info_.stats = f.stats;
    info_.weights = f.weights;
    if (ls.built == Status::InvalidArgument) {
      info_.world = model::validate(model::view(local_));
      return milp::MilpStatus::InvalidInput;
    }
    if (ls.built == Status::Ok) {
      info_.period_pivots += r.iterations;
      info_.period_scorings += ls.scorings;
      count_solve(r);
      info_.objective = r.objective;
      info_.bound = r.best_bound;
      info_.local_robots = static_cast<std::uint8_t>(local_.robots.size());
      info_.local_targets = static_cast<std::uint8_t>(local_.targets.size());
      if (r.has_incumbent()) {
        for (std::size_t i = 0; i < local_.robots.size(); ++i) sol_[i] = Point<T>{r.x[f.x[i]], r.x[f.y[i]]};
      }
      // A basis factorization that did not fit the factor pool: shrink like a full problem.
      if (r.status != milp::MilpStatus::CapacityExceeded) return r.status;
    }
    // CapacityExceeded: leave out what matters least first (lexicographic order): the farthest
    // explored rectangle, the neighbours' frontiers from the last, then self's (both the last
    // the world holds: dropped in place, the rest of the world unchanged; a rebuild would choose
    // the same), then the farthest neighbour down to one, then the farthest target, then the
    // last neighbour.
    ++tel_.shrinks;
    if (local_.explored.size() > 0) {
      (void)local_.explored.pop_back();
      explored = local_.explored.size();
      rebuild = false;
    } else if (local_.frontiers.size() > 0) {
      (void)local_.frontiers.pop_back();
      frontiers = local_.frontiers.size();
      rebuild = false;
    } else if (local_.robots.size() > 2) {
      robots = local_.robots.size() - 1;
    } else if (targets > 0 && local_.targets.size() > 0) {
      targets = local_.targets.size() - 1;
    } else if (local_.robots.size() > 1) {
      robots = 1;
    } else {
      return milp::MilpStatus::CapacityExceeded;
    }
  }
}

namespace {
std::uint64_t port_clock(void* ctx) noexcept {
  const port::Radio* radio = static_cast<const port::Radio*>(ctx);
  return radio->ops->now_us(radio->ctx);
}
}  // namespace

milp::Settings<T> PlannerCore::budgeted_solver_settings() noexcept {
  milp::Settings<T> s = settings_.tuning.solver;
  s.initial_solution = nullptr;  // the planner's own (build_and_solve_local), never the caller's
  s.heuristic = nullptr;
  s.heuristic_ctx = nullptr;
  const PlanningBudget& b = settings_.budget;
  if (b.pivots != 0) {
    const std::uint32_t left = info_.period_pivots < b.pivots ? b.pivots - info_.period_pivots : 0u;
    if (left < s.max_iterations) s.max_iterations = left;
  }
  if (b.time_us != 0) {
    const std::uint64_t used = radio_.ops->now_us(radio_.ctx) - period_start_us_;
    const std::uint64_t left = used < b.time_us ? b.time_us - used : 1u;  // 1 us: out of time at the first node
    if (s.time_limit_us == 0 || left < s.time_limit_us) s.time_limit_us = left;
    s.clock = &port_clock;  // the deadline is on the port's clock
    s.clock_ctx = &radio_;
  }
  return s;
}

bool PlannerCore::reachable_for_me(const Point<T>& p, const model::World<T, kMaxLocalRobots>& world) noexcept {
  // Against the world's copies of the obstacles (all of them, trimmed back to its robots).
  return finite_point(p) && model::reachable(self_.pos, p, self_.speed * tau_, box_,
                                             Span<const Rect<T>>(world.obstacles.data(), world.obstacles.size()), *mem_.paths);
}

bool PlannerCore::completes(const model::Target<T>& t) const noexcept {
  // t.required is what the lower-id claimants leave. Lower-priority (higher-id) claimants keep
  // their claim (it binds) while fewer than the requirement claim before them: in id order, the
  // first of them up to what is left (less one for self's own claim) stay on t.
  bool mine = false;
  for (std::size_t c = 0; c < my_claim_count_; ++c) mine = mine || my_claims_[c] == t.id;
  const std::uint32_t later = claims_on(t.id, false);
  const std::uint32_t room = t.required > (mine ? 1u : 0u) ? t.required - (mine ? 1u : 0u) : 0u;
  const std::uint32_t staying = later < room ? later : room;
  return t.required == staying + 1;  // self at t completes it (more: redundant; less: not enough)
}

std::int64_t PlannerCore::score(const Point<T>& me, bool claims) noexcept {
  // scoring_ holds the robots (neighbours at their intentions) and, with claims, the targets
  // reduced by what higher-priority peers claim; T then counts the targets my position
  // completes (Claims::Heard: completes(); else those that need one robot more), C/A/E the
  // whole local configuration; Occupancy::Present: less one apart pair per moving neighbour
  // whose sensing square at its present position mine would overlap.
  Point<T> at[kMaxLocalRobots];
  at[0] = me;
  for (std::size_t i = 1; i < scoring_.robots.size(); ++i) at[i] = scoring_.robots[i].pos;
  const model::Weights w = compare_weights(settings_.weights, settings_.exploration);
  const model::Score s = model::evaluate(model::view(scoring_), Span<const Point<T>>(at, scoring_.robots.size()), w);
  std::int64_t held = 0;
  for (std::size_t k = 0; k < nbr_count_ && settings_.occupancy == Occupancy::Present; ++k) {
    const Peer& p = peers_[nbr_idx_[k]];
    const bool moves = p.heard.intention && dist2(p.state.pos, p.intention) >= T(1e-6);
    if (moves && model::apart_shortfall(me, p.state.pos, self_.sensing + p.state.sensing) > T(0)) ++held;
  }
  if (!claims) return s.weighted - w.gamma * held;
  std::uint32_t mine = 0;
  const bool heard = settings_.claims == Claims::Heard;
  for (std::size_t k = 0; k < scoring_.targets.size(); ++k) {
    if (s.senses(0, k) && (heard ? completes(scoring_.targets[k]) : scoring_.targets[k].required <= 1)) ++mine;
  }
  return w.sum(mine, s.connected, s.apart, s.explore) - w.gamma * held;
}

}  // namespace eta::planner
