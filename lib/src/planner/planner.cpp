#include "eta/planner/planner.hpp"

#include "eta/detail/numeric.hpp"
#include "eta/model/explored.hpp"
#include "eta/model/geometry.hpp"

namespace eta::planner {
namespace {
using T = Scalar;  // the planner's geometry type, in this file

constexpr T kHalfStep = T(0.5) / static_cast<T>(wire::kPositionScale);  ///< fixed-point half resolution [m]
constexpr T kTrimDepth = 8 * kHalfStep;  ///< an obstacle copy may be trimmed this far back to a robot [m]

bool has_intentions(Mode m) noexcept { return m != Mode::Directives; }
bool has_directives(Mode m) noexcept { return m != Mode::Intentions; }

T dist2(const Point<T>& a, const Point<T>& b) noexcept {
  const T dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}
/// Squared distance from p to rectangle r (0 inside).
T dist2(const Point<T>& p, const Rect<T>& r) noexcept {
  const T dx = p.x < r.lo.x ? r.lo.x - p.x : (p.x > r.hi.x ? p.x - r.hi.x : T(0));
  const T dy = p.y < r.lo.y ? r.lo.y - p.y : (p.y > r.hi.y ? p.y - r.hi.y : T(0));
  return dx * dx + dy * dy;
}
bool finite_point(const Point<T>& p) noexcept { return detail::finite(p.x) && detail::finite(p.y); }
bool valid_rect(const Rect<T>& r) noexcept {
  return finite_point(r.lo) && finite_point(r.hi) && r.lo.x < r.hi.x && r.lo.y < r.hi.y;
}
bool near(const Rect<T>& a, const Rect<T>& b) noexcept {
  const T tol = 4 * kHalfStep;
  return detail::abs_of(a.lo.x - b.lo.x) <= tol && detail::abs_of(a.lo.y - b.lo.y) <= tol &&
         detail::abs_of(a.hi.x - b.hi.x) <= tol && detail::abs_of(a.hi.y - b.hi.y) <= tol;
}
wire::Pt to_wire(const Point<T>& p) noexcept { return wire::Pt{static_cast<float>(p.x), static_cast<float>(p.y)}; }
Point<T> from_wire(const wire::Pt& p) noexcept { return Point<T>{static_cast<T>(p.x), static_cast<T>(p.y)}; }
std::uint8_t sat8(std::uint32_t v) noexcept { return v > 255 ? 255 : static_cast<std::uint8_t>(v); }

/// Weights for comparing scores of different local problems (their sizes differ).
model::Weights compare_weights(const model::Weights& user) noexcept {
  return model::resolve_weights(user, kMaxLocalRobots, kMaxExplored);
}
/// A phase's result from its solve's outcome: Ok with an answer (or with the plan kept after a
/// limit); InvalidArgument when the local world was refused (info().world says why);
/// CapacityExceeded when even the smallest local problem did not fit.
Status phase_status(milp::MilpStatus st) noexcept {
  if (st == milp::MilpStatus::InvalidInput) return Status::InvalidArgument;
  if (st == milp::MilpStatus::CapacityExceeded) return Status::CapacityExceeded;
  return Status::Ok;
}
std::int64_t weigh(const model::Weights& w, std::uint32_t t, std::uint32_t c, std::uint32_t a, std::uint32_t e) noexcept {
  return w.alpha * t + w.beta * c + w.gamma * a + w.delta * e;
}

}  // namespace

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

Status PlannerCore::init(port::Radio radio, const PlannerSettings& settings) noexcept {
  if (radio.ops == nullptr || radio.ops->send == nullptr || radio.ops->recv == nullptr || radio.ops->now_us == nullptr ||
      settings.rounds == 0 || settings.mode >= Mode::kCount || settings.max_nodes < 1 || settings.neighbours < 1 ||
      settings.neighbours > kMaxNeighbours) {
    return Status::InvalidArgument;
  }
  radio_ = radio;
  settings_ = settings;
  tel_ = Telemetry{};
  info_ = PlanInfo{};
  targets_.clear();
  obstacles_.clear();
  explored_.clear();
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
  plan_ = self.pos;
  seen_targets_.clear();
  seen_obstacles_.clear();
  for (Peer& p : peers_) p.heard = HeardThisPeriod{};  // what peers said last period is stale now
  nbr_count_ = 0;
  directive_count_ = 0;
  my_claim_count_ = 0;
  info_ = PlanInfo{};
  // The square inscribed in the sensing disc at the current position is explored.
  const T h = self.sensing * T(0.70710678);
  my_square_ = Rect<T>{{detail::max_of(box.lo.x, self.pos.x - h), detail::max_of(box.lo.y, self.pos.y - h)},
                       {detail::min_of(box.hi.x, self.pos.x + h), detail::min_of(box.hi.y, self.pos.y + h)}};
  if (valid_rect(my_square_)) (void)model::add_explored(explored_.view(), my_square_);
  return Status::Ok;
}

Status PlannerCore::observe_target(const model::Target<T>& t) noexcept {
  if (!started_ || !finite_point(t.pos) || t.required == 0) return Status::InvalidArgument;
  if (seen_targets_.push_back(t) != Status::Ok) return Status::Full;
  return learn_target(t);
}

Status PlannerCore::learn_target(const model::Target<T>& t) noexcept {
  for (KnownTarget& k : targets_) {
    if (k.target.id == t.id) {
      k = KnownTarget{t, round_};
      return Status::Ok;
    }
  }
  if (targets_.push_back(KnownTarget{t, round_}) != Status::Ok) {
    // Full: replace the stalest entry if it is older than this round.
    KnownTarget* old = nullptr;
    for (KnownTarget& k : targets_) {
      if (k.round != round_ && (old == nullptr || wire::seq_newer(old->round, k.round))) old = &k;
    }
    if (old == nullptr) {
      ++tel_.knowledge_full;
      return Status::Full;
    }
    *old = KnownTarget{t, round_};
  }
  return Status::Ok;
}

Status PlannerCore::observe_obstacle(const Rect<T>& r) noexcept {
  if (!started_ || !valid_rect(r)) return Status::InvalidArgument;
  for (const Rect<T>& o : seen_obstacles_) {
    if (near(o, r)) return Status::Ok;
  }
  if (seen_obstacles_.push_back(r) != Status::Ok) return Status::Full;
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
  if (obstacles_.push_back(r) != Status::Ok) {
    ++tel_.knowledge_full;
    return Status::Full;
  }
  return Status::Ok;
}

Status PlannerCore::observe_explored(const Rect<T>& r) noexcept {
  if (!started_ || !valid_rect(r)) return Status::InvalidArgument;
  const model::ExploreResult e = model::add_explored(explored_.view(), r);
  if (e == model::ExploreResult::Dropped) {
    ++tel_.knowledge_full;
    return Status::Full;
  }
  return Status::Ok;
}

wire::Header PlannerCore::header(wire::MsgType t) noexcept {
  return wire::Header{wire::kVersion, t, self_.id, seq_++, round_};
}

bool PlannerCore::send(wire::FrameWriter& w) noexcept {
  const std::size_t len = w.finish();
  const std::int32_t r = radio_.ops->send(radio_.ctx, port::kBroadcastId, tx_, len);
  if (r < 0) {
    ++tel_.send_errors;
    return false;
  }
  ++tel_.frames_sent;
  tel_.bytes_sent += static_cast<std::uint32_t>(len);
  return true;
}

Status PlannerCore::share() noexcept {
  if (!started_) return Status::InvalidArgument;
  wire::FrameWriter w(tx_, kMtu);
  w.begin(header(wire::MsgType::State));
  if (!w.put_state(wire::StateMsg{to_wire(self_.pos), static_cast<float>(self_.speed),
                                  static_cast<float>(self_.sensing), static_cast<float>(self_.comm)})) {
    return Status::OutOfRange;
  }
  bool ok = send(w);
  // Observations: own targets, own obstacles (grown by the fixed-point half step, so that the
  // receiver's copy contains the true one), the explored square (shrunk likewise).
  const std::size_t total = seen_targets_.size() + seen_obstacles_.size() + (valid_rect(my_square_) ? 1 : 0);
  std::size_t next = 0;
  while (next < total) {
    w.begin(header(wire::MsgType::Observation));
    (void)w.begin_list();
    while (next < total) {
      wire::ObsItem item;
      if (next < seen_targets_.size()) {
        const model::Target<T>& t = seen_targets_[next];
        item.kind = wire::ObsItem::Target;
        item.id = t.id;
        item.required = t.required;
        item.a = to_wire(t.pos);
      } else if (next < seen_targets_.size() + seen_obstacles_.size()) {
        const Rect<T>& o = seen_obstacles_[next - seen_targets_.size()];
        item.kind = wire::ObsItem::Obstacle;
        item.a = to_wire(Point<T>{o.lo.x - 2 * kHalfStep, o.lo.y - 2 * kHalfStep});
        item.b = to_wire(Point<T>{o.hi.x + 2 * kHalfStep, o.hi.y + 2 * kHalfStep});
      } else {
        item.kind = wire::ObsItem::Explored;
        item.a = to_wire(Point<T>{my_square_.lo.x + 2 * kHalfStep, my_square_.lo.y + 2 * kHalfStep});
        item.b = to_wire(Point<T>{my_square_.hi.x - 2 * kHalfStep, my_square_.hi.y - 2 * kHalfStep});
        if (!(item.a.x < item.b.x && item.a.y < item.b.y)) {
          ++next;
          continue;
        }
      }
      if (!w.put_obs(item)) {
        if (w.items() == 0) ++next;  // cannot be encoded at all (outside the fixed-point range)
        break;
      }
      ++next;
    }
    if (w.items() > 0) ok = send(w) && ok;
  }
  return ok ? Status::Ok : Status::Full;
}

Peer* PlannerCore::peer(std::uint16_t id, bool create) noexcept {
  Peer* free_slot = nullptr;
  Peer* stalest = nullptr;
  for (Peer& p : peers_) {
    if (p.used && p.id == id) return &p;
    if (!p.used && free_slot == nullptr) free_slot = &p;
    if (p.used && p.state_round != round_ && (stalest == nullptr || wire::seq_newer(stalest->state_round, p.state_round))) {
      stalest = &p;
    }
  }
  if (!create) return nullptr;
  Peer* slot = free_slot != nullptr ? free_slot : stalest;
  if (slot == nullptr) return nullptr;
  *slot = Peer{};
  slot->used = true;
  slot->id = id;
  return slot;
}

void PlannerCore::handle(const std::uint8_t* buf, std::size_t len) noexcept {
  auto drop = [this](wire::Drop d) { ++tel_.dropped[static_cast<std::size_t>(d)]; };
  wire::FrameView f;
  wire::Drop d = wire::parse_frame(buf, len, f);
  if (d != wire::Drop::None) return drop(d);
  if (f.header.sender == self_.id || f.header.sender == port::kBroadcastId) return drop(wire::Drop::Malformed);
  // Decoded once, before anything about its sender is touched: a malformed payload is refused
  // first, and it cannot burn a sequence number in the replay window.
  wire::Message m;
  if ((d = wire::decode(f, m)) != wire::Drop::None) return drop(d);
  if (f.header.round != round_) return drop(wire::Drop::Stale);
  if (m.type == wire::MsgType::Assignment && m.count > kMaxTargets) return drop(wire::Drop::Overflow);
  Peer* p = peer(f.header.sender, true);  // any valid frame introduces its sender
  if (p == nullptr) return drop(wire::Drop::Overflow);
  if ((d = p->replay.accept(f.header.seq)) != wire::Drop::None) return drop(d);
  apply(*p, m);
  ++tel_.frames_received;
}

void PlannerCore::apply(Peer& p, const wire::Message& m) noexcept {
  switch (m.type) {
    case wire::MsgType::State:
    case wire::MsgType::Intention: {
      const wire::StateMsg& s = m.state;
      const model::Robot<T> r{p.id, from_wire(s.pos), static_cast<T>(s.speed), static_cast<T>(s.sensing),
                              static_cast<T>(s.comm)};
      if (m.type == wire::MsgType::State) {
        p.state = r;
        p.heard.state = true;
        p.state_round = round_;
      } else {
        if (!p.heard.state) p.state = r;  // missed its State: model it at its intention
        p.state.sensing = r.sensing;
        p.state.comm = r.comm;
        p.intention = r.pos;
        p.heard.intention = true;
      }
      break;
    }
    case wire::MsgType::Observation:
      for (std::size_t k = 0; k < m.count; ++k) {
        const wire::ObsItem& it = m.obs[k];
        if (it.kind == wire::ObsItem::Target) {
          (void)learn_target(model::Target<T>{it.id, from_wire(it.a), it.required});
        } else if (it.kind == wire::ObsItem::Obstacle) {
          (void)learn_obstacle(Rect<T>{from_wire(it.a), from_wire(it.b)});
        } else {
          const Rect<T> r{from_wire(it.a), from_wire(it.b)};
          if (model::add_explored(explored_.view(), r) == model::ExploreResult::Dropped) ++tel_.knowledge_full;
        }
      }
      break;
    case wire::MsgType::Directive:
      for (std::size_t k = 0; k < m.count; ++k) {
        if (m.directives[k].to != self_.id) continue;
        p.directive = from_wire(m.directives[k].pos);
        p.directive_score = m.score;
        p.heard.directive = true;
      }
      break;
    case wire::MsgType::Assignment:
      p.claim_count = 0;  // one Assignment frame carries the whole claim of a round
      for (std::size_t k = 0; k < m.count; ++k) p.claims[p.claim_count++] = m.ids[k];
      p.heard.claims = true;
      break;
  }
}

std::uint32_t PlannerCore::receive() noexcept {
  if (!started_) return 0;
  const std::uint32_t before = tel_.frames_received;
  for (;;) {
    port::RxMeta meta{};
    const std::int32_t r = radio_.ops->recv(radio_.ctx, rx_, sizeof rx_, &meta);
    if (r == 0) break;
    if (r < 0) {
      if (r == port::error_code(Status::NoBufs)) {  // longer than any eta frame: the port dropped it
        ++tel_.dropped[static_cast<std::size_t>(wire::Drop::Short)];
        continue;
      }
      break;  // NotSupported or another port error: nothing more to read now
    }
    handle(rx_, static_cast<std::size_t>(r));
  }
  return tel_.frames_received - before;
}

void PlannerCore::select_neighbours(bool with_intentions) noexcept {
  nbr_count_ = 0;
  // k closest peers with a direct link now (reported this round), ties by id; insertion sort.
  // with_intentions: a peer heard only through its Intention counts too (at that position).
  for (const Peer& p : peers_) {
    const bool fresh = p.heard.state;
    const bool intends = with_intentions && p.heard.intention;
    if (!p.used || !(fresh || intends)) continue;
    const T c = detail::min_of(self_.comm, p.state.comm);
    const T d = dist2(self_.pos, p.state.pos);
    if (d > c * c) continue;
    std::size_t at = nbr_count_;
    while (at > 0) {
      const Peer* q = &peers_[nbr_idx_[at - 1]];
      const T dq = dist2(self_.pos, q->state.pos);
      if (dq < d || (dq == d && q->id < p.id)) break;
      --at;
    }
    const std::size_t k = settings_.neighbours;
    if (at >= k) continue;
    const std::size_t last = nbr_count_ < k ? nbr_count_ : k - 1;
    for (std::size_t q = last; q > at; --q) {
      nbr_ids_[q] = nbr_ids_[q - 1];
      nbr_idx_[q] = nbr_idx_[q - 1];
    }
    nbr_ids_[at] = p.id;
    nbr_idx_[at] = static_cast<std::uint8_t>(&p - peers_);
    if (nbr_count_ < k) ++nbr_count_;
  }
}

void PlannerCore::build_local(model::World<T, kMaxLocalRobots>& out, bool fixed, bool claims, std::size_t robots,
                              std::size_t targets, std::size_t explored) noexcept {
  out = model::World<T, kMaxLocalRobots>{};
  out.box = box_;
  out.tau = tau_;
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
  // Fresh targets, closest first; with claims, what higher-priority neighbours (lower ids)
  // claim is subtracted from the requirement and fully claimed targets are left out.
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
  for (std::size_t q = 0; q < n && out.targets.size() < targets; ++q) {
    model::Target<T> t = targets_[order[q]].target;
    if (claims) {
      std::uint32_t claimed = 0;
      for (std::size_t k = 0; k < nbr_count_; ++k) {
        const Peer* p = &peers_[nbr_idx_[k]];
        if (p->id > self_.id || !p->heard.claims) continue;
        for (std::size_t c = 0; c < p->claim_count; ++c) claimed += p->claims[c] == t.id ? 1u : 0u;
      }
      if (claimed >= t.required) continue;
      t.required = static_cast<std::uint8_t>(t.required - claimed);
    }
    (void)out.targets.push_back(t);
  }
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
  // Explored rectangles closest to self first.
  bool taken[kMaxExplored] = {};
  while (out.explored.size() < explored) {
    std::size_t best = kMaxExplored;
    for (std::size_t i = 0; i < explored_.size(); ++i) {
      if (!taken[i] && (best == kMaxExplored || dist2(self_.pos, explored_[i]) < dist2(self_.pos, explored_[best]))) best = i;
    }
    if (best == kMaxExplored) break;
    taken[best] = true;
    (void)out.explored.push_back(explored_[best]);
  }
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
  for (std::size_t i = 0; i < kMaxLocalRobots; ++i) sol_[i] = Point<T>{};
  for (;;) {
    build_local(local_, fixed, claims, robots, targets, explored);
    for (std::size_t i = 0; i < local_.robots.size(); ++i) sol_[i] = local_.robots[i].pos;
    model::Formulation f;
    const Status b = model::build_formulation(model::view(local_), settings_.weights, mem_.problem, f, settings_.max_hops);
    info_.stats = f.stats;
    info_.weights = f.weights;
    if (b == Status::InvalidArgument) {
      info_.world = model::validate(model::view(local_));
      return milp::MilpStatus::InvalidInput;
    }
    if (b == Status::Ok) {
      milp::Settings<T> s;
      // Start incumbent: everybody where they are now (fixed robots: at their intentions); the
      // heuristic completes the LP's positions at nodes.
      Point<T> here[kMaxLocalRobots];
      for (std::size_t i = 0; i < local_.robots.size(); ++i) here[i] = local_.robots[i].pos;
      mem_.start.search_evaluations = settings_.search_evaluations;
      if (model::index_columns(mem_.problem, f, model::view(local_), mem_.start)) {
        if (model::start_solution(mem_.start, Span<const Point<T>>(here, local_.robots.size()), mem_.start.x)) {
          s.initial_solution = mem_.start.x;
        }
        s.heuristic = &model::complete_lp_positions<T>;
        s.heuristic_ctx = &mem_.start;
        s.heuristic_period = 5;
      }
      s.max_nodes = settings_.max_nodes;
      s.max_iterations = settings_.max_iterations;
      s.dive_period = settings_.dive_period;
      s.heuristic_pivot_percent = settings_.heuristic_pivot_percent;
      s.improve_incumbent = settings_.improve_incumbent;
      const milp::Result<T> r = milp::solve(mem_.problem, mem_.workspace, s);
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
    // explored rectangle, then the farthest neighbour down to one, then the farthest target,
    // then the last neighbour.
    ++tel_.shrinks;
    if (explored > 0 && local_.explored.size() > 0) {
      explored = local_.explored.size() - 1;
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

bool PlannerCore::reachable_for_me(const Point<T>& p, const model::World<T, kMaxLocalRobots>& world) noexcept {
  // Against the world's copies of the obstacles (all of them, trimmed back to its robots).
  return finite_point(p) && model::reachable(self_.pos, p, self_.speed * tau_, box_,
                                             Span<const Rect<T>>(world.obstacles.data(), world.obstacles.size()), *mem_.paths);
}

std::int64_t PlannerCore::score(const Point<T>& me, bool claims) noexcept {
  // scoring_ holds the robots (neighbours at their intentions) and, with claims, the targets
  // reduced by what higher-priority neighbours claim; T then counts only my own coverage plus
  // those claims, C/A/E the whole local configuration.
  Point<T> at[kMaxLocalRobots];
  at[0] = me;
  for (std::size_t i = 1; i < scoring_.robots.size(); ++i) at[i] = scoring_.robots[i].pos;
  const model::Weights w = compare_weights(settings_.weights);
  const model::Score s = model::evaluate(model::view(scoring_), Span<const Point<T>>(at, scoring_.robots.size()), w);
  if (!claims) return s.weighted;
  std::uint32_t mine = 0;
  for (std::size_t k = 0; k < scoring_.targets.size(); ++k) {
    if ((s.covers[0] >> k & 1u) != 0 && scoring_.targets[k].required <= 1) ++mine;
  }
  return weigh(w, mine, s.connected, s.apart, s.outside);
}

Status PlannerCore::plan() noexcept {
  if (!started_) return Status::InvalidArgument;
  select_neighbours(false);
  const milp::MilpStatus st = solve_local(false, false);
  own_score_ = model::Score{};
  plan_ = self_.pos;
  directive_count_ = 0;
  if (reachable_for_me(sol_[0], local_)) {
    plan_ = sol_[0];
  } else {
    ++tel_.fallbacks;
  }
  // Directives: the positions this solution gives the neighbours (each re-checked by its receiver).
  for (std::size_t i = 1; i < local_.robots.size(); ++i) {
    directive_to_[directive_count_] = local_.robots[i].id;
    directives_[directive_count_++] = sol_[i];
  }
  Point<T> at[kMaxLocalRobots];
  at[0] = plan_;
  for (std::size_t i = 1; i < local_.robots.size(); ++i) at[i] = sol_[i];
  own_score_ = model::evaluate(model::view(local_), Span<const Point<T>>(at, local_.robots.size()),
                               compare_weights(settings_.weights));
  info_.chosen_from = self_.id;
  compute_claims(local_);
  return phase_status(st);
}

void PlannerCore::compute_claims(const model::World<T, kMaxLocalRobots>& world) noexcept {
  // The targets still in play in the world the plan was chosen in (with target assignment: not
  // fully claimed by higher-priority neighbours) that the plan senses.
  my_claim_count_ = 0;
  for (const model::Target<T>& t : world.targets) {
    const T s = self_.sensing;
    if (dist2(plan_, t.pos) <= s * s && my_claim_count_ < kMaxTargets) my_claims_[my_claim_count_++] = t.id;
  }
}

Status PlannerCore::exchange() noexcept {
  if (!started_) return Status::InvalidArgument;
  bool ok = true;
  wire::FrameWriter w(tx_, kMtu);
  if (has_intentions(settings_.mode)) {
    w.begin(header(wire::MsgType::Intention));
    ok = w.put_state(wire::StateMsg{to_wire(plan_), static_cast<float>(self_.speed), static_cast<float>(self_.sensing),
                                    static_cast<float>(self_.comm)}) &&
         send(w) && ok;
  }
  if (has_directives(settings_.mode) && directive_count_ > 0) {
    const wire::ScoreTag tag{sat8(own_score_.covered), sat8(own_score_.connected), sat8(own_score_.apart),
                             sat8(own_score_.outside)};
    std::size_t next = 0;
    while (next < directive_count_) {
      w.begin(header(wire::MsgType::Directive));
      (void)w.begin_directives(tag);
      while (next < directive_count_ && w.put_directive(wire::DirectiveEntry{directive_to_[next], to_wire(directives_[next])})) ++next;
      if (w.items() == 0) {
        ++next;  // outside the fixed-point range: not sent
        continue;
      }
      ok = send(w) && ok;
    }
  }
  if (settings_.mode == Mode::IntentionsDirectivesTargets) {
    w.begin(header(wire::MsgType::Assignment));
    (void)w.begin_list();
    for (std::size_t k = 0; k < my_claim_count_; ++k) {
      if (!w.put_assignment(my_claims_[k])) break;
    }
    ok = send(w) && ok;
  }
  return ok ? Status::Ok : Status::Full;
}

Status PlannerCore::update() noexcept {
  if (!started_) return Status::InvalidArgument;
  const Mode mode = settings_.mode;
  const bool claims = mode == Mode::IntentionsDirectivesTargets;
  info_.resolved_alone = false;
  select_neighbours(true);
  if (mode == Mode::Intentions) {
    // Re-solve for self alone, neighbours fixed at their intentions.
    // A re-solve without an answer keeps the plan (sol_ would be where the robot is now).
    const milp::MilpStatus st = solve_local(true, false);
    if (milp::has_solution(st) && reachable_for_me(sol_[0], local_)) {
      plan_ = sol_[0];
      info_.resolved_alone = true;
      info_.chosen_from = self_.id;
    } else if (milp::has_solution(st)) {
      ++tel_.fallbacks;
    }
    compute_claims(local_);
    return phase_status(st);
  }
  // Candidates: own plan and every neighbour's directive. With directives alone the sender's own
  // score decides (ours is the local solution's) in the world plan() solved; otherwise every
  // candidate is scored in the scoring world, neighbours at their intentions.
  const model::Weights w = compare_weights(settings_.weights);
  const model::World<T, kMaxLocalRobots>& world = mode == Mode::Directives ? local_ : scoring_;
  if (mode != Mode::Directives) build_local(scoring_, true, claims, std::size_t{nbr_count_} + 1, settings_.local_targets, settings_.local_explored);
  // With target assignment a claim binds: the targets this robot claimed and no higher-priority
  // neighbour claims (still in the scoring world after the claims filter) stay covered, so that
  // the robots that yielded them to it can rely on it.
  std::uint8_t kept[kMaxTargets];
  std::size_t nkept = 0;
  for (std::size_t c = 0; c < my_claim_count_ && claims; ++c) {
    for (const model::Target<T>& t : scoring_.targets) {
      if (t.id == my_claims_[c]) kept[nkept++] = t.id;
    }
  }
  auto keeps_claims = [&](const Point<T>& at) {
    for (std::size_t c = 0; c < nkept; ++c) {
      for (const model::Target<T>& t : scoring_.targets) {
        if (t.id == kept[c] && dist2(at, t.pos) > self_.sensing * self_.sensing) return false;
      }
    }
    return true;
  };
  Point<T> best = plan_;
  std::uint16_t best_from = self_.id;
  std::int64_t best_score = mode == Mode::Directives
                                ? weigh(w, own_score_.covered, own_score_.connected, own_score_.apart, own_score_.outside)
                                : score(plan_, claims);
  for (std::size_t k = 0; k < nbr_count_; ++k) {
    const Peer* p = &peers_[nbr_idx_[k]];
    if (!p->heard.directive) continue;
    const wire::ScoreTag& s = p->directive_score;
    const std::int64_t v = mode == Mode::Directives ? weigh(w, s.covered, s.connected, s.apart, s.outside)
                                                    : score(p->directive, claims);
    if ((v > best_score || (v == best_score && p->id < best_from)) && keeps_claims(p->directive) &&
        reachable_for_me(p->directive, world)) {
      best = p->directive;
      best_from = p->id;
      best_score = v;
    }
  }
  bool claimed = false;  // does a higher-priority neighbour claim a target this robot knows?
  for (std::size_t k = 0; k < nbr_count_ && claims; ++k) {
    const Peer& p = peers_[nbr_idx_[k]];
    claimed = claimed || (p.id < self_.id && p.heard.claims && p.claim_count > 0);
  }
  milp::MilpStatus st = milp::MilpStatus::Optimal;  // no re-solve: nothing went wrong
  if (claimed) {
    // Target assignment: also re-solve alone for what the claims leave (spare robots spread out
    // and explore); scored the same way. Without such claims the candidates above suffice.
    st = solve_local(true, true);
    const Point<T> alone = sol_[0];
    const std::int64_t v = score(alone, true);
    if (milp::has_solution(st) && v >= best_score && keeps_claims(alone) && reachable_for_me(alone, world)) {
      best = alone;  // ties: the re-solve knows the claims
      best_from = self_.id;
      best_score = v;
      info_.resolved_alone = true;
    }
  }
  plan_ = best;
  info_.chosen_from = best_from;
  compute_claims(world);
  return phase_status(st);
}

}  // namespace eta::planner
