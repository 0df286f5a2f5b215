// The period's exchange: share (state and observations), plan, exchange (intentions, directives,
// assignments) and update (the best of own plan, directives and the re-solve).
#include "planner_internal.hpp"

#include "eta/model/evaluator.hpp"

namespace eta::planner {
using namespace internal;

wire::Header PlannerCore::header(wire::MsgType t) noexcept {
  return wire::Header{wire::kVersion, t, self_.id, seq_++, round_};
}

wire::FrameWriter PlannerCore::writer() noexcept {
  return wire::FrameWriter(tx_, kMtu, kWireAuth && settings_.authenticate ? &settings_.key : nullptr);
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
  wire::FrameWriter w = writer();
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
                               compare_weights(settings_.weights, settings_.exploration));
  info_.chosen_from = self_.id;
  compute_claims(local_);
  return phase_status(st);
}

void PlannerCore::compute_claims(const model::World<T, kMaxLocalRobots>& world) noexcept {
  // The targets still in play in the world the plan was chosen in (with target assignment: not
  // fully claimed by higher-priority peers) that the plan senses.
  my_claim_count_ = 0;
  for (const model::Target<T>& t : world.targets) {
    const T s = self_.sensing;
    if (dist2(plan_, t.pos) <= s * s && my_claim_count_ < kMaxTargets) my_claims_[my_claim_count_++] = t.id;
  }
}

Status PlannerCore::exchange() noexcept {
  if (!started_) return Status::InvalidArgument;
  bool ok = true;
  wire::FrameWriter w = writer();
  if (has_intentions(settings_.mode)) {
    w.begin(header(wire::MsgType::Intention));
    ok = w.put_state(wire::StateMsg{to_wire(plan_), static_cast<float>(self_.speed), static_cast<float>(self_.sensing),
                                    static_cast<float>(self_.comm)}) &&
         send(w) && ok;
  }
  if (has_directives(settings_.mode) && directive_count_ > 0) {
    const wire::ScoreTag tag{sat8(own_score_.covered), sat8(own_score_.connected), sat8(own_score_.apart),
                             sat8(own_score_.explore)};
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

Status PlannerCore::resolve_against_intentions() noexcept {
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

std::size_t PlannerCore::binding_claims(std::uint8_t* kept) const noexcept {
  std::size_t nkept = 0;
  for (std::size_t c = 0; c < my_claim_count_; ++c) {
    for (const model::Target<T>& t : scoring_.targets) {
      if (t.id == my_claims_[c]) kept[nkept++] = t.id;
    }
  }
  return nkept;
}

bool PlannerCore::senses_all(const Point<T>& at, const std::uint8_t* kept, std::size_t nkept) const noexcept {
  for (std::size_t c = 0; c < nkept; ++c) {
    for (const model::Target<T>& t : scoring_.targets) {
      if (t.id == kept[c] && dist2(at, t.pos) > self_.sensing * self_.sensing) return false;
    }
  }
  return true;
}

bool PlannerCore::abandoned(const Point<T>& at) const noexcept {
  for (std::size_t q = 0; q < abandoned_count_; ++q) {
    if (dist2(at, abandoned_[q]) < T(1e-6)) return true;
  }
  return false;
}

Status PlannerCore::update() noexcept {
  if (!started_) return Status::InvalidArgument;
  const Mode mode = settings_.mode;
  const bool claims = mode == Mode::IntentionsDirectivesTargets;
  info_.resolved_alone = false;
  // From the second exchange round on, robots change their plans by turns (round r: those with
  // id + r even): neighbours that answer each other's intentions at the same time swap back and
  // forth (measured: 2-cycles in 36-38 of 400 periods by round 4); one round is unchanged. And a
  // plan given up in this period is not taken again (abandoned_): the neighbours' directives are
  // those of plan() time, and going back to one after the exchange moved on made a later round
  // worse than the one before (round 5 on average, 40 generated scenarios).
  if (updates_ < 255) ++updates_;
  if (updates_ >= 2 && ((self_.id + updates_) & 1u) != 0) {
    info_.chosen_from = self_.id;
    return Status::Ok;
  }
  select_neighbours(true);
  if (mode == Mode::Intentions) return resolve_against_intentions();
  // Candidates: own plan and every neighbour's directive. With directives alone the sender's own
  // score decides (ours is the local solution's) in the world plan() solved; otherwise every
  // candidate is scored in the scoring world, neighbours at their intentions.
  const model::Weights w = compare_weights(settings_.weights, settings_.exploration);
  const model::World<T, kMaxLocalRobots>& world = mode == Mode::Directives ? local_ : scoring_;
  const bool cut_by_claims = mode != Mode::Directives &&
                             build_local(scoring_, true, claims, std::size_t{nbr_count_} + 1, settings_.local_targets, settings_.local_explored);
  // With target assignment a claim binds: the targets this robot claimed and no higher-priority
  // peer claims (still in the scoring world after the claims filter) stay covered, so that
  // the robots that yielded them to it can rely on it.
  std::uint8_t kept[kMaxTargets];
  const std::size_t nkept = claims ? binding_claims(kept) : 0;
  const auto keeps_claims = [&](const Point<T>& at) { return senses_all(at, kept, nkept); };
  Point<T> best = plan_;
  std::uint16_t best_from = self_.id;
  std::int64_t best_score = mode == Mode::Directives
                                ? w.sum(own_score_.covered, own_score_.connected, own_score_.apart, own_score_.explore)
                                : score(plan_, claims);
  for (std::size_t k = 0; k < nbr_count_; ++k) {
    const Peer* p = &peers_[nbr_idx_[k]];
    if (!p->heard.directive) continue;
    const wire::ScoreTag& s = p->directive_score;
    const std::int64_t v = mode == Mode::Directives ? w.sum(s.covered, s.connected, s.apart, s.outside)
                                                    : score(p->directive, claims);
    if ((v > best_score || (v == best_score && p->id < best_from)) && keeps_claims(p->directive) && !abandoned(p->directive) &&
        reachable_for_me(p->directive, world)) {
      best = p->directive;
      best_from = p->id;
      best_score = v;
    }
  }
  // Re-solve alone: Claims::Heard where a higher-priority peer's claim cut a target of the
  // scoring world (build_local above), else where a higher-priority neighbour claims anything.
  bool claimed = claims && settings_.claims == Claims::Heard && cut_by_claims;
  for (std::size_t k = 0; k < nbr_count_ && claims && settings_.claims == Claims::Neighbours; ++k) {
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
    if (milp::has_solution(st) && v >= best_score && keeps_claims(alone) && !abandoned(alone) && reachable_for_me(alone, world)) {
      best = alone;  // ties: the re-solve knows the claims
      best_from = self_.id;
      best_score = v;
      info_.resolved_alone = true;
    }
  }
  if (dist2(best, plan_) >= T(1e-6) && abandoned_count_ < kMaxAbandoned) abandoned_[abandoned_count_++] = plan_;
  plan_ = best;
  info_.chosen_from = best_from;
  compute_claims(world);
  return phase_status(st);
}

}  // namespace eta::planner
