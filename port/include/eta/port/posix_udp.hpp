// The radio contract over non-blocking POSIX UDP sockets (Linux-class robots, host teams).
// One socket per robot, bound to its own IPv4 address and UDP port; broadcast is one datagram
// to every team member's port (an IP network has no radio range: the sender reaches all).
// A datagram is one eta frame, unchanged. The link-layer sender id of a received frame is the
// id whose address:port the datagram came from; datagrams from unknown sources are dropped and
// counted. Clock: CLOCK_MONOTONIC [us] (one clock for every process on a machine); a frame's
// rx_time_us is the kernel's arrival timestamp on that clock, not the time recv read it (Linux
// turns receive timestamps on asynchronously: frames in the first milliseconds after the first
// timestamping socket of the system opens are stamped when read).
// No heap: the context below is plain data the caller owns; socket headers stay in the .cpp.
#pragma once
#include <cstddef>
#include <cstdint>

#include "eta/port/radio.hpp"

namespace eta::port {

inline constexpr std::size_t kUdpMaxPeers = 64;   ///< team members one port can address
inline constexpr std::uint32_t kIpv4Loopback = 0x7F000001u;  ///< 127.0.0.1 (host byte order)

struct UdpEndpoint {
  std::uint16_t id = 0;                 ///< robot id (0..65534)
  std::uint32_t ipv4 = kIpv4Loopback;   ///< host byte order
  std::uint16_t udp_port = 0;
};

struct UdpStats {
  std::uint32_t tx_datagrams = 0;        ///< datagrams handed to the kernel
  std::uint32_t tx_errors = 0;           ///< sendto refused (buffer full, unreachable, ...)
  std::uint32_t rx_frames = 0;           ///< frames returned by recv
  std::uint32_t rx_unknown_source = 0;   ///< datagrams from an address:port of no team member
  std::uint32_t rx_oversize = 0;         ///< datagrams larger than the caller's buffer (dropped)
  int last_errno = 0;                    ///< errno of the last failing system call
};

/// A port instance. Fill `self` and the team with udp_add_peer, then ops->init (binds the socket).
struct UdpPort {
  UdpEndpoint self{};
  UdpEndpoint peers[kUdpMaxPeers] = {};
  std::size_t peer_count = 0;
  int fd = -1;
  UdpStats stats{};
};

/// Adds a team member. @retval Full past kUdpMaxPeers, InvalidArgument for a duplicate id, the
/// broadcast id, or port 0 (the team is unchanged then).
Status udp_add_peer(UdpPort& p, const UdpEndpoint& e) noexcept;
/// The operations: init binds a non-blocking socket on `self` (udp_port 0: the system picks
/// one and init writes it back; Unavailable when the system refuses: the errno is in
/// stats.last_errno); send/recv before init return -Unavailable.
const RadioOps& posix_udp_ops() noexcept;
inline Radio udp_radio(UdpPort& p) noexcept { return Radio{&posix_udp_ops(), &p}; }
/// Closes the socket (idempotent).
void udp_close(UdpPort& p) noexcept;

}  // namespace eta::port
