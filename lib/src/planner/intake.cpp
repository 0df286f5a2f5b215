// The peer table and message intake: frames from the radio, validated, decoded once, applied;
// the k closest neighbours of the period.
#include "planner_internal.hpp"

#include "eta/model/explored.hpp"

namespace eta::planner {
using namespace internal;

Peer* PlannerCore::peer(std::uint16_t id, bool create, const Point<T>* at) noexcept {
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
  if (slot == nullptr && at != nullptr) {
    // Every slot holds a peer heard this round: keep the nearest (the neighbours are the k
    // closest), never evicting a neighbour already selected this period.
    slot = farthest_beyond(peers_, peers_ + kMaxRobots, dist2(self_.pos, *at), [this](const Peer& p) {
      for (std::size_t k = 0; k < nbr_count_; ++k) {
        if (nbr_idx_[k] == &p - peers_) return T(-1);  // a neighbour of this period: never given up
      }
      return dist2(self_.pos, p.state.pos);
    });
  }
  if (slot == nullptr) return nullptr;
  if (slot->used) ++tel_.overflow.peers_replaced;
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
  // Authenticated first: nothing of a frame without the team's tag is looked at further.
  if (kWireAuth && settings_.authenticate && !wire::authentic(f, settings_.key)) return drop(wire::Drop::Auth);
  if (f.header.sender == self_.id || f.header.sender == port::kBroadcastId) return drop(wire::Drop::Malformed);
  // Decoded once, before anything about its sender is touched: a malformed payload is refused
  // first, and it cannot burn a sequence number in the replay window.
  wire::Message m;
  if ((d = wire::decode(f, m)) != wire::Drop::None) return drop(d);
  if (f.header.round != round_) return drop(wire::Drop::Stale);
  if (m.type == wire::MsgType::Assignment && m.count > kMaxTargets) return drop(wire::Drop::Overflow);
  // Any valid frame introduces its sender; a State or an Intention says where it is.
  const bool placed = m.type == wire::MsgType::State || m.type == wire::MsgType::Intention;
  const Point<T> at = placed ? from_wire(m.state.pos) : Point<T>{};
  Peer* p = peer(f.header.sender, true, placed ? &at : nullptr);
  if (p == nullptr) {
    ++tel_.overflow.peers_dropped;
    return drop(wire::Drop::Overflow);
  }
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
          (void)remember_explored(r);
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

}  // namespace eta::planner
