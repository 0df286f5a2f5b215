// The radio contract over Eclipse Cyclone DDS (the middleware under ROS 2): one best-effort
// topic "eta_frames" of eta_dds::Frame samples {sender (key), dest, payload = one eta frame}
// (port/cyclonedds/eta_frame.idl). Every robot writes its own instance (key = its id) and reads
// every other instance; a frame for another robot (dest neither self nor kBroadcastId) is
// skipped. Discovery, transport and QoS are DDS's; the QoS (reader and writer alike):
//   reliability BEST_EFFORT   a lost sample stays lost, as on a radio (the planner expects loss);
//                             RELIABLE with DdsPort::reliable (lock step counts every frame sent)
//   durability VOLATILE       no history for late joiners: a frame is for its period only
//   history KEEP_LAST 32      per sender: a reader that falls more than 32 frames of one sender
//                             behind loses the oldest (a period sends about 6)
//   ignore_local PARTICIPANT  a robot never reads its own frames
// Best effort drops what is written before the reader has discovered the writer: wait until
// cyclonedds_matched() reaches the team size - 1 (plus a short settle) before the first period.
// Loopback only: run with CYCLONEDDS_URI=file://<repo>/port/cyclonedds/loopback.xml.
// Clock: CLOCK_MONOTONIC [us]; a frame's rx_time_us is its source timestamp (DDS gives no
// reception time) on that clock. eta's code here allocates nothing; Cyclone DDS allocates
// internally (host-class port; DEV-004).
#pragma once
#include <cstdint>

#include "eta/port/radio.hpp"

namespace eta::port {

struct DdsStats {
  std::uint32_t tx_samples = 0, tx_errors = 0;
  std::uint32_t rx_frames = 0;
  std::uint32_t rx_other_dest = 0;   ///< samples addressed to another robot (skipped)
  std::uint32_t rx_oversize = 0;     ///< samples larger than the caller's buffer (dropped)
  std::int32_t last_error = 0;       ///< last DDS return code < 0
};

/// A port instance: set self_id and domain_id, then ops->init (creates the participant).
struct DdsPort {
  std::uint16_t self_id = 0;
  std::uint32_t domain_id = 0;
  /// RELIABLE instead of BEST_EFFORT, reader and writer (every robot of a team alike): a run that
  /// must see every frame sent, such as eta_node --lockstep, where a sample lost on a loaded
  /// machine would stall the phase.
  bool reliable = false;
  std::int32_t participant = 0, topic = 0, reader = 0, writer = 0;  ///< dds_entity_t handles (0: none)
  DdsStats stats{};
};

/// init: Unavailable when DDS refuses (the code is in stats.last_error); send/recv before init
/// return -Unavailable.
const RadioOps& cyclonedds_ops() noexcept;
inline Radio dds_radio(DdsPort& p) noexcept { return Radio{&cyclonedds_ops(), &p}; }
/// Remote peers matched both ways: min(writers our reader matched, readers our writer matched);
/// negative on error.
std::int32_t cyclonedds_matched(const DdsPort& p) noexcept;
/// Deletes the participant and everything in it (idempotent).
void cyclonedds_close(DdsPort& p) noexcept;

}  // namespace eta::port
