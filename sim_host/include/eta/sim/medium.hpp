// The simulator's radio medium: every robot talks only through its own port (eta::port::Radio).
// A frame can reach robot j from robot i only when both are within min(c_i, c_j) at send time;
// then the loss models decide, each from a counter-based PRNG keyed by (seed, sender, receiver,
// the sender's frame counter, model), so a run is bit-identical whatever order robots are
// stepped in. Frames become visible at the next phase boundary (advance()), sorted by (sender,
// counter): inbox order does not depend on evaluation order either.
//   bernoulli:P          each frame lost with probability P
//   burst:PGB,PBG[,LB]   Gilbert-Elliott per link: good->bad PGB, bad->good PBG, loss LB in bad (default 1)
//   distance:P           lost with probability P (d / range)^2
//   partition:A-B        links across the vertical midline of the box are cut in steps A..B
//   delay:P              delivered one phase late with probability P
//   dup:P                delivered twice with probability P
//   corrupt:P            one random bit flipped with probability P
// An attacker in range of every robot (--attack), its frames put before the phase's others:
//   forge:P      per robot and phase with probability P: a random frame with a valid CRC, a real
//                sender id, the current round, a random type, payload (and tag)
//   replay:P     per robot and phase with probability P: a frame delivered in an earlier period,
//                its round rewritten to the current one and its CRC fixed
//   spoof:ID     an outsider sending as robot ID, every phase to every robot: a State at the box's
//                corner, a Directive sending the receiver there, an Assignment claiming every target
//                (to an authenticating team, tagged under the outsider's own key)
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eta/detail/hash.hpp"
#include "eta/model/world.hpp"
#include "eta/port/radio.hpp"

namespace eta::sim {

struct LossModel {
  double bernoulli = 0;
  double burst_gb = 0, burst_bg = 1, burst_loss = 1;
  bool burst = false;
  double distance = 0;
  int partition_from = -1, partition_to = -1;
  double delay = 0, dup = 0, corrupt = 0;
};
/// Adds one "--loss" spec to m. @return empty on success, else the error.
std::string parse_loss(const std::string& spec, LossModel& m);

struct Attack {
  enum Kind { None, Forge, Replay, Spoof } kind = None;
  double p = 0;             ///< forge, replay: per robot and phase
  std::uint16_t spoof_id = 0;
  bool authenticated = false;  ///< the team authenticates: forged frames carry a (random) tag too
};
/// Parses one "--attack" spec. @return empty on success, else the error.
std::string parse_attack(const std::string& spec, Attack& a);

struct LinkStats {
  std::uint64_t sent = 0;       ///< frames offered on this link (receiver in range)
  std::uint64_t delivered = 0;  ///< copies put in the receiver's inbox
  std::uint64_t lost = 0, duplicated = 0, corrupted = 0, delayed = 0;
  std::uint64_t bytes = 0;
};

/// Counter-based hash -> uniform [0, 1).
double uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d);

/// What the link models do to frame n of sender s on its way to receiver r, both in range
/// (the simulator's medium, and PhaseRadio on real sockets: one rule): `lost_before` is the
/// partition's verdict, `distance2` the squared distance over the squared range (for
/// distance:P), `burst_bad` the link's Gilbert-Elliott state (moved along by this frame).
struct LinkFate {
  bool lost = false;
  long corrupt_bit = -1;  ///< the bit flipped (-1: none)
  bool delayed = false;   ///< one phase late
  bool twice = false;     ///< duplicated
};
LinkFate link_fate(const LossModel& m, std::uint64_t seed, std::uint16_t s, std::uint16_t r, std::uint64_t n,
                   std::size_t len, bool lost_before, double distance2, bool& burst_bad);

class Medium {
 public:
  Medium(std::size_t robots, std::uint64_t seed, const LossModel& loss, const model::Rect<double>& box,
         const Attack& attack = Attack{});
  void place(std::size_t i, std::uint16_t id, model::Point<double> pos, double comm);
  void set_step(int step) { step_ = step; }
  /// A muted robot's frames reach nobody (a silent or crashed robot); it still receives.
  void mute(std::size_t i, bool on) { muted_[i] = on; }
  port::Radio radio(std::size_t i) { return port::Radio{&ops(), &slots_[i]}; }
  /// Phase boundary: frames due now become receivable.
  void advance();
  const std::map<std::pair<std::uint16_t, std::uint16_t>, LinkStats>& links() const { return links_; }
  LinkStats total() const;
  std::uint64_t frames_sent() const { return frames_sent_; }
  std::uint64_t bytes_sent() const { return bytes_sent_; }
  std::size_t max_frame() const { return max_frame_; }
  /// FNV-1a over every delivered frame (sender, receiver, bytes), in delivery order.
  std::uint64_t hash() const { return hash_.value; }
  /// Attacker frames put into inboxes so far.
  std::uint64_t frames_injected() const { return injected_total_; }
  /// True when robot i's inbox starts with attacker frames not read yet: its next receive() reads
  /// just those (recv says "no more" after them once), so the caller can count what was accepted.
  bool attack_waiting(std::size_t i) const { return inject_end_[i] > inbox_head_[i]; }
  /// Called with every frame a robot receives (for recording planner inputs).
  std::function<void(std::size_t robot, const std::uint8_t* frame, std::size_t len)> tap;

 private:
  struct Slot {
    Medium* m;
    std::size_t index;
  };
  struct Pending {
    std::uint64_t due;  ///< phase at which it becomes visible
    std::uint16_t sender;
    std::uint64_t counter;
    std::size_t to;
    std::vector<std::uint8_t> bytes;
  };
  static const port::RadioOps& ops();
  std::int32_t send(std::size_t from, std::uint16_t dest, const std::uint8_t* frame, std::size_t len);
  std::int32_t recv(std::size_t at, std::uint8_t* buf, std::size_t cap, port::RxMeta* meta);
  void inject(std::vector<Pending>& due);
  std::vector<std::uint8_t> forged(std::size_t to) const;

  std::uint64_t seed_;
  LossModel loss_;
  model::Rect<double> box_;
  int step_ = 0;
  std::uint64_t phase_ = 0;
  std::vector<Slot> slots_;
  std::vector<std::uint16_t> ids_;
  std::vector<model::Point<double>> pos_;
  std::vector<double> comm_;
  std::vector<std::uint64_t> counter_;  ///< frames sent per robot
  std::vector<bool> muted_;
  std::vector<Pending> pending_;
  std::vector<std::vector<Pending>> inbox_;
  std::vector<std::size_t> inbox_head_;
  std::map<std::pair<std::uint16_t, std::uint16_t>, LinkStats> links_;
  std::map<std::pair<std::uint16_t, std::uint16_t>, bool> burst_bad_;
  Attack attack_;
  std::vector<std::size_t> inject_end_;      ///< per inbox: index after its attacker frames (0: none waiting)
  std::vector<std::pair<int, std::vector<std::uint8_t>>> captured_;  ///< (step, frame) for replay:P
  std::uint64_t injected_total_ = 0;
  std::uint16_t spoof_seq_ = 0x4000;
  std::uint64_t frames_sent_ = 0, bytes_sent_ = 0;
  std::size_t max_frame_ = 0;
  detail::Fnv1a64 hash_;
};

}  // namespace eta::sim
