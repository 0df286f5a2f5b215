// A team as one process per robot: the pieces eta_node (one robot over a real port) and
// eta_team (the launcher) share. Ground truth is computed by every node from the shared
// scenario file (truth.hpp): targets move deterministically, a node senses and moves only its
// own robot, and the launcher scores the team from the nodes' logs with the simulator's code.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "eta/port/radio.hpp"
#include "eta/sim/scenario.hpp"
#include "eta/wire/codec.hpp"
#include "eta/sim/run.hpp"

namespace eta::sim {

/// The real-time period schedule every node follows on the machine's CLOCK_MONOTONIC.
/// Period `step` (1-based) starts at start_us + (step - 1) period_us. It has rounds + 1 phase
/// boundaries, boundary k (0..rounds) at period start + (k + 1) period_us / (rounds + 2):
///   period start: sense, begin_period, share()
///   boundary 0:   receive(), plan(), exchange()        (round 1)
///   boundary k:   receive(), update(), exchange()      (round k + 1; not after the last round)
///   boundary R:   receive(), update(), then move
/// The work after boundary k is due by boundary k + 1 (the last by the period's end): a node
/// that finishes later counts a deadline miss and its late frames reach the next phase.
struct Schedule {
  std::uint64_t start_us = 0;
  std::uint64_t period_us = 1000000;
  int rounds = 1;
  std::uint64_t period_start(int step) const {
    return start_us + static_cast<std::uint64_t>(step - 1) * period_us;
  }
  std::uint64_t boundary(int step, int k) const {
    return period_start(step) + static_cast<std::uint64_t>(k + 1) * period_us / static_cast<std::uint64_t>(rounds + 2);
  }
  /// When the work after boundary k is due.
  std::uint64_t due(int step, int k) const { return k < rounds ? boundary(step, k + 1) : period_start(step + 1); }
};

/// Between a network port and a planner (eta_node). Holds the frames that arrive during a phase
/// (by the port's rx_time_us, so a robot that reads late still sorts each frame into the phase
/// it arrived in) and hands them over at the phase boundary, sorted by sender (arrival order
/// within a sender): what the simulator's medium does. A wired network has no radio range, so with `range_gate`
/// a frame is handed over only if its sender's State frame of this period puts it within
/// min(own comm, sender's comm) of this robot (positions as the State frame carries them,
/// 1/128 m); frames of senders without a State this period are held back too.
/// With link models (set_links), the frames in range then meet the simulator's models exactly as
/// in its medium (link_fate: same hash, same seed, frame n = the sender's n-th frame, counted on
/// arrival): a lossy team over real sockets. Models that need true positions (distance,
/// partition) or the medium's phase clock (delay) are refused (link_models_supported).
/// Two ways to close a phase: release(boundary_us) in real time (the frames that arrived before
/// it), or release_counts(sent) in lock step (each sender's first sent[s] frames so far, as the
/// launcher counted them): the same frames whatever the machine's load.
class PhaseRadio {
 public:
  struct Stats {
    std::uint64_t received = 0;      ///< frames read from the port
    std::uint64_t delivered = 0;     ///< handed to the planner
    std::uint64_t out_of_range = 0;  ///< range gate: sender too far
    std::uint64_t no_state = 0;      ///< range gate: sender's position unknown this period
    std::uint64_t port_errors = 0;   ///< negative returns of the port's recv
    std::uint64_t overflow = 0;      ///< frames dropped because kMaxHeld were already waiting
    std::uint64_t lost = 0, corrupted = 0, duplicated = 0;  ///< by the link models
    std::uint64_t sent = 0;          ///< frames the planner sent
    std::size_t max_sent = 0;        ///< longest frame sent [bytes]
  };
  /// Per sender id: frames (lock step: the counts a phase releases).
  using Counts = std::map<std::uint16_t, std::uint64_t>;
  /// Frames that may wait for a boundary: a flood beyond that is dropped and counted.
  static constexpr std::size_t kMaxHeld = 4096;
  PhaseRadio(port::Radio inner, bool range_gate) : inner_(inner), gate_(range_gate) {}
  /// The link models of a lossy run, for frames to robot `self` (the seed as eta_sim's --seed).
  void set_links(const LossModel& m, std::uint64_t seed, std::uint16_t self) {
    links_ = m;
    seed_ = seed;
    self_ = self;
  }
  PhaseRadio(const PhaseRadio&) = delete;
  PhaseRadio& operator=(const PhaseRadio&) = delete;
  /// Own state for this period's range gate (round = the planner's round).
  void begin_period(std::uint16_t round, double x, double y, double comm);
  /// Reads every frame the port has now into the held list.
  void poll();
  /// Phase boundary at boundary_us (port clock): the frames received before it become the
  /// planner's (sorted, gated); later ones stay held for the next boundary.
  void release(std::uint64_t boundary_us);
  /// A robot's position and range for the range gate.
  struct Position {
    std::uint16_t id;
    double x, y, comm;
  };
  /// Lock step: the phase's frames are each sender's first sent[s] (cumulative) frames; false
  /// while some have not arrived yet (poll and try again). `exact`: every robot's true position
  /// this period (the launcher relays them, as the simulator's medium knows them), for the range
  /// gate in place of the States' 1/128 m positions: the gate then decides as the medium does.
  bool release_counts(const Counts& sent, const std::vector<Position>& exact);
  /// The radio to give the planner: send goes to the port; recv serves released frames.
  port::Radio radio() { return port::Radio{&ops(), this}; }
  const Stats& stats() const { return stats_; }

 private:
  struct Held {
    std::uint16_t sender;
    std::uint64_t rx_us;
    std::uint64_t n;  ///< the sender's frame number (its frames counted on arrival)
    std::vector<std::uint8_t> bytes;
  };
  void hand_over(std::vector<Held>& now);
  static const port::RadioOps& ops();
  port::Radio inner_;
  bool gate_;
  std::uint16_t round_ = 0;
  double x_ = 0, y_ = 0, comm_ = 0;
  std::vector<Position> positions_;  ///< senders' States of this period
  std::vector<Position> exact_;      ///< lock step: true positions (empty: the States')
  std::vector<Held> held_, ready_;
  Counts arrived_;                   ///< frames per sender so far
  LossModel links_;
  std::uint64_t seed_ = 0;
  std::uint16_t self_ = 0;
  std::map<std::uint16_t, bool> burst_bad_;  ///< per sender: the link's Gilbert-Elliott state
  std::size_t next_ = 0;
  Stats stats_;
};

/// Empty when PhaseRadio can apply m exactly as the simulator does, else which model it cannot.
std::string link_models_supported(const LossModel& m);

/// One robot-period of a node, as its log records it (positions exact: hexadecimal floats).
struct NodeStep {
  int step = 0;
  Point2d before{}, after{};
  bool blocked = false;
  int violations = 0;
  double plan_us = 0;            ///< plan() + update() time of the period
  int deadline_misses = 0;       ///< phases whose work finished after it was due
  std::vector<int> sensed;       ///< indices (scenario order) of the targets it sensed
  std::vector<int> claims;       ///< target ids its final plan claims
  std::uint32_t frames_in = 0;   ///< frames handed to the planner this period
  int unsolved = 0;              ///< local solves this period without an answer (e.g. capacity_exceeded)
  std::string last_status;       ///< the period's last local solve outcome (milp::to_string), "-" if none
};

struct NodeLog {
  std::uint16_t id = 0;
  std::string method;
  std::vector<NodeStep> steps;
  std::uint64_t frames_sent = 0, bytes_sent = 0, max_frame = 0;
  std::uint64_t dropped[static_cast<std::size_t>(wire::Drop::kCount)] = {};  ///< by eta::wire::Drop reason
  std::uint64_t out_of_range = 0, no_state = 0, port_errors = 0, overflow = 0;
  bool complete = false;           ///< the node wrote its final line
};

/// Log lines (one per period, then a telemetry line and "end").
std::string format_node_header(std::uint16_t id, const std::string& method, int steps, int rounds);
std::string format_node_step(const NodeStep& s);
std::string format_node_footer(const NodeLog& totals);
/// @return empty on success, else "line N: what is wrong".
std::string parse_node_log(const std::string& text, NodeLog& out);

/// The team's result from its nodes' logs (one per scenario robot, any order): positions as
/// the nodes moved, scored by the simulator's ground-truth code. @return empty, else why not.
std::string assemble_team(const Scenario& s, Method m, const SimOptions& o, const std::vector<NodeLog>& logs,
                          MethodResult& out);

/// Compares two runs' allocations: every robot's position after every step (bit for bit) and
/// the covered / known counts. @return empty when identical, else the first differences.
std::string compare_allocation(const Scenario& s, const MethodResult& a, const MethodResult& b);

}  // namespace eta::sim
