#include "eta/sim/truth.hpp"

#include "eta/sim/simulator.hpp"

#include <algorithm>
#include <cmath>

namespace eta::sim {

std::uint32_t solves_without_answer(const planner::Telemetry& t) {
  std::uint32_t n = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(milp::MilpStatus::kCount); ++k) {
    if (!milp::has_solution(static_cast<milp::MilpStatus>(k))) n += t.status[k];
  }
  return n;
}

double dist(const Point2d& a, const Point2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

double dist_to_rect(const Point2d& p, const Rect2d& r) {
  const double dx = p.x < r.lo.x ? r.lo.x - p.x : (p.x > r.hi.x ? p.x - r.hi.x : 0.0);
  const double dy = p.y < r.lo.y ? r.lo.y - p.y : (p.y > r.hi.y ? p.y - r.hi.y : 0.0);
  return std::hypot(dx, dy);
}
model::Point<Scalar> to_scalar(const Point2d& p) { return {static_cast<Scalar>(p.x), static_cast<Scalar>(p.y)}; }
model::Rect<Scalar> to_scalar(const Rect2d& r) { return {to_scalar(r.lo), to_scalar(r.hi)}; }
Point2d to_double(const model::Point<Scalar>& p) { return Point2d{static_cast<double>(p.x), static_cast<double>(p.y)}; }

Truth::Truth(const Scenario& sc) : s(sc) {
  for (const auto& r : sc.robots) pos.push_back(r.start);
  knows_obstacle.assign(sc.robots.size(), std::vector<bool>(sc.obstacles.size(), false));
  explored.resize(sc.robots.size());
  for (auto& e : explored) {
    for (const auto& r : sc.explored) (void)model::add_explored(e.explored.view(), r);
  }
  sensed.resize(sc.robots.size());
  for (std::size_t i = 0; i < sensed.size(); ++i) {
    model::grid_reset(sensed_view(i), to_scalar(sc.box));
    for (const auto& r : sc.explored) (void)model::grid_mark(sensed_view(i), to_scalar(r));
    const double q = sc.robots[i].sensing * 0.70710678;
    const Point2d p = sc.robots[i].start;
    (void)model::grid_mark(sensed_view(i), to_scalar(Rect2d{{std::max(sc.box.lo.x, p.x - q), std::max(sc.box.lo.y, p.y - q)},
                                                            {std::min(sc.box.hi.x, p.x + q), std::min(sc.box.hi.y, p.y + q)}}));
  }
  const double w = sc.box.hi.x - sc.box.lo.x, h = sc.box.hi.y - sc.box.lo.y;
  cell = std::max(0.1, std::max(w, h) / 2000);
  grid_w = static_cast<std::size_t>(std::ceil(w / cell));
  grid_h = static_cast<std::size_t>(std::ceil(h / cell));
  swept.assign(grid_w * grid_h, 0);
  for (const auto& r : sc.explored) sweep(r);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const double q = sc.robots[i].sensing * 0.70710678;
    sweep(Rect2d{{pos[i].x - q, pos[i].y - q}, {pos[i].x + q, pos[i].y + q}});
  }
}

void Truth::sweep(const Rect2d& r) {
  // Cells whose centre lies in r (clipped to the box).
  const auto first = [this](double lo, double origin, std::size_t n) {
    const double k = std::ceil((lo - origin) / cell - 0.5);
    return static_cast<std::size_t>(std::min(static_cast<double>(n), std::max(0.0, k)));
  };
  const std::size_t x0 = first(r.lo.x, s.box.lo.x, grid_w), x1 = first(r.hi.x, s.box.lo.x, grid_w);
  const std::size_t y0 = first(r.lo.y, s.box.lo.y, grid_h), y1 = first(r.hi.y, s.box.lo.y, grid_h);
  for (std::size_t y = y0; y < y1; ++y) {
    for (std::size_t x = x0; x < x1; ++x) {
      std::uint8_t& c = swept[y * grid_w + x];
      swept_cells += c == 0 ? 1 : 0;
      c = 1;
    }
  }
}

double dist_to_l1_disc(const Point2d& p, const Point2d& c, double r) {
  // By symmetry in the quadrant a, b >= 0: the nearest point is on the edge x + y = r (its
  // foot when that lies between the corners (r, 0) and (0, r), else the nearer corner).
  const double a = std::abs(p.x - c.x), b = std::abs(p.y - c.y);
  if (a + b <= r) return 0.0;
  if (r <= 0) return std::hypot(a, b);
  const double fx = (a - b + r) / 2;
  if (fx >= 0 && fx <= r) return (a + b - r) / std::sqrt(2.0);
  return fx > r ? std::hypot(a - r, b) : std::hypot(a, b - r);
}

long reachable_target_periods(const Scenario& s, int steps) {
  long periods = 0;
  for (int step = 1; step <= steps; ++step) {
    for (const ScenarioTarget& t : s.targets) {
      if (!t.exists(step)) continue;
      const Point2d at = t.at((step - 1) * s.tau, s.tau);
      for (const ScenarioRobot& r : s.robots) {
        if (dist_to_l1_disc(at, r.start, r.speed * s.tau * (step - 1)) <= r.sensing) {
          ++periods;
          break;
        }
      }
    }
  }
  return periods;
}

bool Truth::senses(std::size_t i, const ScenarioTarget& t, int step) const {
  return t.exists(step) && dist(pos[i], t.at((step - 1) * s.tau, s.tau)) <= s.robots[i].sensing;
}

void Truth::sense_obstacles(std::size_t i) {
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    if (dist_to_rect(pos[i], s.obstacles[k]) <= s.robots[i].sensing) knows_obstacle[i][k] = true;
  }
}

void Truth::mark_explored(std::size_t i) {
  const double h = s.robots[i].sensing * 0.70710678;
  Rect2d sq{{std::max(s.box.lo.x, pos[i].x - h), std::max(s.box.lo.y, pos[i].y - h)},
       {std::min(s.box.hi.x, pos[i].x + h), std::min(s.box.hi.y, pos[i].y + h)}};
  if (sq.lo.x < sq.hi.x && sq.lo.y < sq.hi.y) (void)model::add_explored(explored[i].explored.view(), sq);
  sweep(sq);
  model::grid_age(sensed_view(i));
  if (sq.lo.x < sq.hi.x && sq.lo.y < sq.hi.y) (void)model::grid_mark(sensed_view(i), to_scalar(sq));
}

model::GridView<Scalar> Truth::sensed_view(std::size_t i) {
  model::GridView<Scalar> g = sensed[i].view();
  g.n = kNewGroundGrid;
  return g;
}

std::size_t grid_cells(const planner::PlannerSettings& ps) {
  if (ps.explored_view == planner::ExploredView::Reach) return kSimGrid;
  return ps.exploration == planner::Exploration::NewGround ? kNewGroundGrid : kSimGrid;
}

model::GridView<Scalar> unite_sensed(const Truth& tr, const std::vector<std::size_t>& members, model::ExploredGrid<Scalar, kSimGrid>& out) {
  model::GridView<Scalar> o = out.view();
  o.n = kNewGroundGrid;
  model::grid_reset(o, to_scalar(tr.s.box));
  for (std::size_t i : members) {
    const std::uint8_t* ages = tr.sensed[i].ages();
    const std::uint8_t* bits = tr.sensed[i].bits();
    for (std::size_t k = 0; k < (kNewGroundGrid * kNewGroundGrid + 1) / 2; ++k) {
      const unsigned lo = std::min<unsigned>(o.ages[k] & 0x0Fu, ages[k] & 0x0Fu), hi = std::min<unsigned>(o.ages[k] >> 4u, ages[k] >> 4u);
      o.ages[k] = static_cast<std::uint8_t>(lo | (hi << 4));
    }
    for (std::size_t k = 0; k < (kNewGroundGrid * kNewGroundGrid + 7) / 8; ++k) o.bits[k] = static_cast<std::uint8_t>(o.bits[k] | bits[k]);
  }
  return o;
}

Span<const Rect2d> Truth::obstacles_near(const Point2d& from, double reach) {
  near_.clear();
  const double r = reach * (1 + 1e-4) + 1e-3;
  for (const auto& o : s.obstacles) {
    if (o.hi.x >= from.x - r && o.lo.x <= from.x + r && o.hi.y >= from.y - r && o.lo.y <= from.y + r) near_.push_back(o);
  }
  if (near_.size() > kMaxObstacles) {
    paths_overfull = true;
    near_.clear();
  }
  return Span<const Rect2d>(near_.data(), near_.size());
}

bool Truth::move(std::size_t i, const Point2d& plan) {
  const Span<const Rect2d> all = obstacles_near(pos[i], budget(i));
  if (paths_overfull) return false;  // the run stops with that error; the robot holds
  const double d = model::rectilinear_distance(pos[i], plan, s.box, all, paths);
  if (d <= budget(i) * (1 + 1e-4) + 1e-4) {
    pos[i] = plan;
    return true;
  }
  const Point2d from = pos[i];
  constexpr int kSamples = 200;
  for (int k = 1; k <= kSamples; ++k) {
    const double f = static_cast<double>(k) / kSamples;
    const Point2d p{from.x + f * (plan.x - from.x), from.y + f * (plan.y - from.y)};
    bool inside = false;
    for (const auto& o : s.obstacles) {
      // Keep the clearance the planner keeps (2 cm) from the obstacle that stopped it.
      const Rect2d grown{{o.lo.x - 0.02, o.lo.y - 0.02}, {o.hi.x + 0.02, o.hi.y + 0.02}};
      inside = inside || grown.interior_contains(p);
    }
    if (inside || !(model::rectilinear_distance(from, p, s.box, all, paths) <= budget(i))) break;
    pos[i] = p;
  }
  return false;
}

int Truth::violations(std::size_t i, const Point2d& before) {
  int v = 0;
  if (!s.box.contains(pos[i])) ++v;
  for (const auto& o : s.obstacles) {
    if (o.interior_contains(pos[i])) ++v;
  }
  const double d = model::rectilinear_distance(before, pos[i], s.box, obstacles_near(before, budget(i)), paths);
  if (!(d <= budget(i) * (1 + 1e-4) + 1e-4)) ++v;
  return v;
}

bool team_objective(const Truth& tr, int step, const std::vector<bool>& known, const std::vector<Point2d>& at,
                    std::int64_t* objective, int* connected) {
  const Scenario& s = tr.s;
  if (s.robots.size() > kMaxRobots || at.size() != s.robots.size()) return false;
  model::World<double> w;
  w.box = s.box;
  w.tau = s.tau;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    (void)w.robots.push_back(model::Robot<double>{r.id, at[i], r.speed, r.sensing, r.comm});
  }
  for (std::size_t k = 0; k < s.targets.size(); ++k) {
    const auto& t = s.targets[k];
    if (!t.exists(step) || !known[k] || w.targets.size() >= kMaxTargets) continue;
    (void)w.targets.push_back(model::Target<double>{t.id, t.at(step * s.tau, s.tau), t.required});
  }
  model::World<double, 1> all;  // the team's explored union (bounded like the robots' own stores)
  for (const auto& e : tr.explored) {
    for (const auto& r : e.explored) (void)model::add_explored(all.explored.view(), r);
  }
  for (const auto& r : all.explored) (void)w.explored.push_back(r);
  const auto wt = model::resolve_weights(s.weights, w.robots.size(), w.explored.size());
  const model::Score sc = model::evaluate(model::view(w), Span<const model::Point<double>>(at.data(), at.size()), wt);
  *objective = sc.weighted;
  *connected = static_cast<int>(sc.connected);
  return true;
}

void score_step(Truth& tr, int step, const std::vector<bool>& known, StepRecord& rec) {
  const Scenario& s = tr.s;
  for (std::size_t k = 0; k < s.targets.size(); ++k) {
    const auto& t = s.targets[k];
    if (!t.exists(step)) continue;
    const Point2d at = t.at(step * s.tau, s.tau);
    rec.target_pos.push_back(at);
    rec.target_id.push_back(t.id);
    rec.target_required.push_back(t.required);
    rec.target_known.push_back(known[k]);
    int n = 0;
    for (std::size_t i = 0; i < s.robots.size(); ++i) n += dist(tr.pos[i], at) <= s.robots[i].sensing ? 1 : 0;
    const bool covered = n >= t.required;
    rec.target_covered.push_back(covered);
    if (known[k] && covered) ++rec.covered;
  }
  // The team's explored union (bounded like the robots' own stores), for the pictures.
  model::World<double, 1> all;
  for (const auto& e : tr.explored) {
    for (const auto& r : e.explored) (void)model::add_explored(all.explored.view(), r);
  }
  for (const auto& r : all.explored) rec.explored.push_back(r);
  // Term A (as the evaluator counts it) and the explored union's area, for any team size.
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    for (std::size_t j = i + 1; j < s.robots.size(); ++j) {
      const double r = s.robots[i].sensing + s.robots[j].sensing;
      const double dx = tr.pos[i].x - tr.pos[j].x, dy = tr.pos[i].y - tr.pos[j].y;
      if (dx * dx + dy * dy >= r * r) ++rec.apart;
    }
  }
  rec.explored_area = static_cast<double>(tr.swept_cells) * tr.cell * tr.cell;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    for (const Rect2d& e : rec.explored) rec.outside += e.interior_contains(tr.pos[i]) ? 0 : 1;
  }
  rec.obstacle_known.assign(s.obstacles.size(), false);
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      if (tr.knows_obstacle[i][k]) rec.obstacle_known[k] = true;
    }
  }
  if (!team_objective(tr, step, known, tr.pos, &rec.objective, &rec.connected)) {
    // More robots than one model world holds: C as the evaluator counts it (pairs in one
    // component of the link graph), by union-find; the objective is left at 0.
    const std::size_t n = s.robots.size();
    std::vector<std::size_t> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = i;
    auto find = [&parent](std::size_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double c = std::min(s.robots[i].comm, s.robots[j].comm);
        const double dx = tr.pos[i].x - tr.pos[j].x, dy = tr.pos[i].y - tr.pos[j].y;
        if (dx * dx + dy * dy <= c * c) parent[find(i)] = find(j);
      }
    }
    std::vector<int> size(n, 0);
    for (std::size_t i = 0; i < n; ++i) ++size[find(i)];
    for (int z : size) rec.connected += z * (z - 1) / 2;
  }
}

int claim_conflicts(const Scenario& s, const std::map<int, int>& claimers) {
  int conflicts = 0;
  for (const auto& t : s.targets) {
    const auto it = claimers.find(t.id);
    if (it != claimers.end() && it->second > t.required) conflicts += it->second - t.required;
  }
  return conflicts;
}

const char* to_string(Capacity c) {
  switch (c) {
    case Capacity::Default: return "default";
    case Capacity::Medium: return "medium";
    case Capacity::Small: return "small";
    default: return "?";
  }
}

const char* to_string(Preset p) {
  switch (p) {
    case Preset::Default: return "default";
    case Preset::NewGround: return "new-ground";
    case Preset::Exploring: return "exploring";
    default: return "?";
  }
}

planner::PlannerSettings planner_settings(const Scenario& s, Method m, const SimOptions& o) {
  planner::PlannerSettings ps;
  ps.mode = m == Method::Int      ? planner::Mode::Intentions
            : m == Method::Dir    ? planner::Mode::Directives
            : m == Method::IntDir ? planner::Mode::IntentionsDirectives
                                  : planner::Mode::IntentionsDirectivesTargets;
  ps.rounds = static_cast<std::uint8_t>(o.rounds);
  ps.budget = o.budget;
  ps.weights = s.weights;
  ps.authenticate = o.authenticate;
  ps.key = o.key;
  if (o.capacity == Capacity::Medium) ps = planner::settings_for<planner::MediumConfig>(ps);
  if (o.capacity == Capacity::Small) ps = planner::settings_for<planner::SmallConfig>(ps);
  ps.neighbours = static_cast<std::uint8_t>(std::min<int>(s.k, ps.neighbours));
  if (o.preset == Preset::NewGround) ps = planner::new_ground_settings(ps);
  if (o.preset == Preset::Exploring) ps = planner::exploring_settings(ps);
  if (o.local_explored >= 0) ps.local_explored = static_cast<std::uint8_t>(o.local_explored);
  if (o.explored_view >= 0) ps.explored_view = static_cast<planner::ExploredView>(o.explored_view);
  if (o.claims >= 0) ps.claims = static_cast<planner::Claims>(o.claims);
  if (o.occupancy >= 0) ps.occupancy = static_cast<planner::Occupancy>(o.occupancy);
  if (o.explored_margin >= 0) ps.explored_margin_percent = static_cast<std::uint8_t>(o.explored_margin);
  if (o.local_explorers >= 0) ps.local_explorers = static_cast<std::uint8_t>(o.local_explorers);
  if (o.eta_nodes >= 0) ps.tuning.solver.max_nodes = static_cast<std::uint32_t>(o.eta_nodes);
  if (o.search_restarts >= 0) ps.tuning.search_restarts = static_cast<std::uint8_t>(o.search_restarts);
  if (o.search_restart_calls >= 0) ps.tuning.search_restart_calls = static_cast<std::uint8_t>(o.search_restart_calls);
  if (o.search_stall >= 0) ps.tuning.search_stall = static_cast<std::uint32_t>(o.search_stall);
  if (o.heuristic_period >= 0) ps.tuning.solver.heuristic_period = static_cast<std::uint32_t>(o.heuristic_period);
  return ps;
}

template <typename Planner>
std::string begin_robot_period(Truth& tr, std::size_t i, int step, std::uint16_t round, Planner& p,
                               std::vector<bool>& known, const ObservationHook& hook) {
  const Scenario& s = tr.s;
  const auto& r = s.robots[i];
  auto record = [&hook](ObservationKind kind, int id, int req, double x0, double y0, double x1, double y1) {
    if (hook) hook(kind, id, req, x0, y0, x1, y1);
  };
  tr.sense_obstacles(i);
  const model::Robot<Scalar> self{r.id, to_scalar(tr.pos[i]), static_cast<Scalar>(r.speed), static_cast<Scalar>(r.sensing),
                                  static_cast<Scalar>(r.comm)};
  if (p.begin_period(round, self, to_scalar(s.box), static_cast<Scalar>(s.tau)) != Status::Ok) {
    return "begin_period refused a valid state";
  }
  if (step == 1) {
    for (const auto& e : s.explored) {
      (void)p.observe_explored(to_scalar(e));  // known to everyone at the start
      record(ObservationKind::Explored, 0, 0, e.lo.x, e.lo.y, e.hi.x, e.hi.y);
    }
  }
  for (std::size_t k = 0; k < s.targets.size(); ++k) {
    if (!tr.senses(i, s.targets[k], step)) continue;
    known[k] = true;
    const auto& t = s.targets[k];
    const Point2d at = t.at(step * s.tau, s.tau);
    (void)p.observe_target(model::Target<Scalar>{t.id, to_scalar(at), t.required});
    record(ObservationKind::Target, t.id, t.required, at.x, at.y, 0, 0);
  }
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    if (dist_to_rect(tr.pos[i], s.obstacles[k]) <= r.sensing) {
      (void)p.observe_obstacle(to_scalar(s.obstacles[k]));
      const Rect2d& ob = s.obstacles[k];
      record(ObservationKind::Obstacle, 0, 0, ob.lo.x, ob.lo.y, ob.hi.x, ob.hi.y);
    }
  }
  return "";
}

template std::string begin_robot_period<planner::PlannerCore>(Truth&, std::size_t, int, std::uint16_t, planner::PlannerCore&,
                                                               std::vector<bool>&, const ObservationHook&);
template std::string begin_robot_period<RemoteRobot>(Truth&, std::size_t, int, std::uint16_t, RemoteRobot&, std::vector<bool>&,
                                                     const ObservationHook&);

}  // namespace eta::sim
