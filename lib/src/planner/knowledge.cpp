// The planner's knowledge: settings, the period's own state, targets, obstacles and explored
// area from own sensing and from neighbours' reports.
#include "planner_internal.hpp"

#include "eta/model/explored.hpp"

namespace eta::planner {
using namespace internal;

const char* to_string(Mode m) noexcept {
  switch (m) {
    case Mode::Intentions: return "int";
    case Mode::Directives: return "dir";
    case Mode::IntentionsDirectives: return "intdir";
    case Mode::IntentionsDirectivesTargets: return "intdirtgt";
    case Mode::kCount: break;
  }
  return "unknown";
}

const char* to_string(Exploration e) noexcept {
  switch (e) {
    case Exploration::Rectangles: return "rectangles";
    case Exploration::NewGround: return "new-ground";
    case Exploration::kCount: break;
  }
  return "unknown";
}

const char* to_string(Claims c) noexcept {
  switch (c) {
    case Claims::Neighbours: return "neighbours";
    case Claims::Heard: return "heard";
    case Claims::kCount: break;
  }
  return "unknown";
}

const char* to_string(Occupancy o) noexcept {
  switch (o) {
    case Occupancy::Intentions: return "intentions";
    case Occupancy::Present: return "present";
    case Occupancy::kCount: break;
  }
  return "unknown";
}

Status PlannerCore::init(port::Radio radio, const PlannerSettings& settings) noexcept {
  if (radio.ops == nullptr || radio.ops->send == nullptr || radio.ops->recv == nullptr || radio.ops->now_us == nullptr ||
      settings.rounds == 0 || settings.mode >= Mode::kCount || settings.explored_view >= ExploredView::kCount ||
      settings.exploration >= Exploration::kCount || settings.claims >= Claims::kCount ||
      settings.occupancy >= Occupancy::kCount || settings.frontiers.per_robot > model::kFrontiersPerRobot ||
      settings.tuning.solver.max_nodes < 1 || settings.neighbours < 1 || settings.neighbours > kMaxNeighbours ||
      settings.tuning.search_restarts > kMaxSearchRestarts || settings.local_targets > kMaxTargets ||
      settings.local_explored > kMaxExplored) {
    return Status::InvalidArgument;
  }
  const milp::Settings<T>& solver = settings.tuning.solver;
  if ((solver.probing_rounds != 0 || solver.node_propagation || solver.pump_rounds != 0 || solver.reliability != 0) &&
      solver.extensions == nullptr) {
    return Status::InvalidArgument;
  }
  if (settings.authenticate && !kWireAuth) return Status::NotSupported;
  if (settings.explored_view == ExploredView::Reach && mem_.grid.n == 0) return Status::NotSupported;
  if (settings.exploration == Exploration::NewGround && mem_.grid.n == 0) return Status::NotSupported;
  if (settings.authenticate && kMtu < wire::kMinMtuAuth) return Status::InvalidArgument;
  radio_ = radio;
  settings_ = settings;
  tel_ = Telemetry{};
  info_ = PlanInfo{};
  targets_.clear();
  obstacles_.clear();
  explored_.clear();
  model::grid_reset(mem_.grid, Rect<T>{});
  for (Peer& p : peers_) p = Peer{};
  nbr_count_ = 0;
  seq_ = 0;
  started_ = false;
  if (radio.ops->init != nullptr) {
    const Status s = radio.ops->init(radio.ctx);
    if (s != Status::Ok && s != Status::NotSupported) return s;
  }
  return Status::Ok;
}

Status PlannerCore::begin_period(std::uint16_t round, const model::Robot<T>& self, const Rect<T>& box, T tau) noexcept {
  if (radio_.ops == nullptr) return Status::InvalidArgument;
  if (!valid_rect(box) || !finite_point(self.pos) || !detail::finite(self.speed) || !detail::finite(self.sensing) ||
      !detail::finite(self.comm) || self.speed < 0 || self.sensing <= 0 || self.comm <= 0 || !detail::finite(tau) ||
      tau <= 0 || !box.contains(self.pos) || self.id == port::kBroadcastId) {
    return Status::InvalidArgument;
  }
  self_ = self;
  box_ = box;
  tau_ = tau;
  round_ = round;
  started_ = true;
  info_.period_pivots = 0;
  info_.period_scorings = 0;
  if (settings_.budget.time_us != 0) period_start_us_ = radio_.ops->now_us(radio_.ctx);
  plan_ = self.pos;
  seen_targets_.clear();
  seen_obstacles_.clear();
  for (Peer& p : peers_) {
    p.heard = HeardThisPeriod{};  // what peers said last period is stale now
    // A frame counts only in its own round (the round is in the header, and under its tag when
    // authenticated), so the replay window starts afresh: each sequence number once per round.
    // A restarted peer (its sequence numbers start over) is heard at once.
    p.replay.reset();
  }
  nbr_count_ = 0;
  directive_count_ = 0;
  my_claim_count_ = 0;
  updates_ = 0;
  abandoned_count_ = 0;
  info_ = PlanInfo{};
  // The square inscribed in the sensing disc at the current position is explored.
  const T h = self.sensing * T(0.70710678);
  my_square_ = Rect<T>{{detail::max_of(box.lo.x, self.pos.x - h), detail::max_of(box.lo.y, self.pos.y - h)},
                       {detail::min_of(box.hi.x, self.pos.x + h), detail::min_of(box.hi.y, self.pos.y + h)}};
  // The explored grid is laid over the box of the first period (a new box starts it afresh).
  if (mem_.grid.n > 0) {
    const Rect<T>& laid = *mem_.grid.box;
    if (laid.lo.x != box.lo.x || laid.lo.y != box.lo.y || laid.hi.x != box.hi.x || laid.hi.y != box.hi.y) {
      model::grid_reset(mem_.grid, box);
    }
    model::grid_age(mem_.grid);  // a period passed: what was sensed is a period older
  }
  if (valid_rect(my_square_)) {
    (void)model::add_explored(explored_.view(), my_square_);  // own square: a drop is not counted
    (void)model::grid_mark(mem_.grid, my_square_);
  }
  return Status::Ok;
}

Status PlannerCore::observe_target(const model::Target<T>& t) noexcept {
  if (!started_ || !finite_point(t.pos) || t.required == 0) return Status::InvalidArgument;
  bool shared = false;
  for (model::Target<T>& s : seen_targets_) {
    if (s.id == t.id) {
      s = t;
      shared = true;
    }
  }
  if (!shared && seen_targets_.try_push_back(t) != Status::Ok) ++tel_.overflow.sensing_unshared;
  return learn_target(t);
}

Status PlannerCore::learn_target(const model::Target<T>& t) noexcept {
  for (KnownTarget& k : targets_) {
    if (k.target.id == t.id) {
      k = KnownTarget{t, round_};
      return Status::Ok;
    }
  }
  if (targets_.try_push_back(KnownTarget{t, round_}) == Status::Ok) return Status::Ok;
  // Full: replace the stalest entry older than this round; if every entry is of this round,
  // keep the nearest to self (the local MILP takes the closest ones).
  KnownTarget* old = nullptr;
  for (KnownTarget& k : targets_) {
    if (k.round != round_ && (old == nullptr || wire::seq_newer(old->round, k.round))) old = &k;
  }
  if (old == nullptr) {
    old = farthest_beyond(targets_.begin(), targets_.end(), dist2(self_.pos, t.pos),
                          [this](const KnownTarget& k) { return dist2(self_.pos, k.target.pos); });
  }
  if (old == nullptr) {
    ++tel_.overflow.targets_dropped;
    return Status::Full;
  }
  *old = KnownTarget{t, round_};
  ++tel_.overflow.targets_replaced;
  return Status::Ok;
}

Status PlannerCore::observe_obstacle(const Rect<T>& r) noexcept {
  if (!started_ || !valid_rect(r)) return Status::InvalidArgument;
  bool shared = false;
  for (const Rect<T>& o : seen_obstacles_) shared = shared || near(o, r);
  if (!shared && seen_obstacles_.try_push_back(r) != Status::Ok) ++tel_.overflow.sensing_unshared;
  return learn_obstacle(r);
}

Status PlannerCore::learn_obstacle(const Rect<T>& r) noexcept {
  for (Rect<T>& o : obstacles_) {
    if (near(o, r)) {
      // Keep the union of both copies: never shrink an obstacle.
      o = Rect<T>{{detail::min_of(o.lo.x, r.lo.x), detail::min_of(o.lo.y, r.lo.y)},
                  {detail::max_of(o.hi.x, r.hi.x), detail::max_of(o.hi.y, r.hi.y)}};
      return Status::Ok;
    }
  }
  if (obstacles_.try_push_back(r) == Status::Ok) return Status::Ok;
  // Full: keep the obstacles nearest to self (the ones its moves and reachability checks meet;
  // an evicted far one is learned again when the robot comes near it).
  Rect<T>* far = farthest_beyond(obstacles_.begin(), obstacles_.end(), dist2(self_.pos, r),
                                 [this](const Rect<T>& o) { return dist2(self_.pos, o); });
  if (far == nullptr) {
    ++tel_.overflow.obstacles_dropped;
    return Status::Full;
  }
  *far = r;
  ++tel_.overflow.obstacles_replaced;
  return Status::Ok;
}

Status PlannerCore::observe_explored(const Rect<T>& r) noexcept {
  if (!started_ || !valid_rect(r)) return Status::InvalidArgument;
  return remember_explored(r) ? Status::Ok : Status::Full;
}

bool PlannerCore::remember_explored(const Rect<T>& r) noexcept {
  (void)model::grid_mark(mem_.grid, r);  // Invalid (a bad rectangle, or no grid) marks nothing
  if (model::add_explored(explored_.view(), r) != model::ExploreResult::Dropped) return true;
  ++tel_.overflow.explored_dropped;
  return false;
}

}  // namespace eta::planner
