#include "eta/port/posix_udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "../posix/posix_clock.hpp"

namespace eta::port {
namespace {

constexpr std::size_t kMaxDatagram = 255;  ///< the largest frame any eta MTU allows

sockaddr_in address_of(const UdpEndpoint& e) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.udp_port);
  a.sin_addr.s_addr = htonl(e.ipv4);
  return a;
}

std::uint64_t udp_now(void*) noexcept { return posix::monotonic_us(); }

Status udp_init(void* ctx) noexcept {
  auto& p = *static_cast<UdpPort*>(ctx);
  udp_close(p);
  p.stats = UdpStats{};
  if (p.self.id == kBroadcastId) return Status::InvalidArgument;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    p.stats.last_errno = errno;
    return Status::Unavailable;
  }
  // Kernel receive timestamps: rx_time_us is when the datagram arrived, not when it was read.
  const int on = 1;
  (void)::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  const sockaddr_in a = address_of(p.self);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    p.stats.last_errno = errno;
    ::close(fd);
    return Status::Unavailable;
  }
  sockaddr_in bound{};
  socklen_t bound_len = sizeof bound;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &bound_len) == 0) p.self.udp_port = ntohs(bound.sin_port);
  p.fd = fd;
  return Status::Ok;
}

bool send_one(UdpPort& p, const UdpEndpoint& to, const std::uint8_t* frame, std::size_t len) noexcept {
  const sockaddr_in a = address_of(to);
  const ssize_t n = ::sendto(p.fd, frame, len, 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  if (n == static_cast<ssize_t>(len)) {
    ++p.stats.tx_datagrams;
    return true;
  }
  ++p.stats.tx_errors;
  p.stats.last_errno = n < 0 ? errno : EMSGSIZE;
  return false;
}

std::int32_t udp_send(void* ctx, std::uint16_t dest, const std::uint8_t* frame, std::size_t len) noexcept {
  auto& p = *static_cast<UdpPort*>(ctx);
  if (p.fd < 0) return error_code(Status::Unavailable);
  if (len > kMaxDatagram) return error_code(Status::NoBufs);
  std::size_t tried = 0, ok = 0;
  for (std::size_t k = 0; k < p.peer_count; ++k) {
    const UdpEndpoint& e = p.peers[k];
    if (e.id == p.self.id || (dest != kBroadcastId && dest != e.id)) continue;
    ++tried;
    if (send_one(p, e, frame, len)) ++ok;
  }
  // Nobody with that id: the frame is on the air and heard by nobody, as on a radio.
  if (tried > 0 && ok == 0) return error_code(Status::Full);
  return static_cast<std::int32_t>(len);
}

std::int32_t udp_recv(void* ctx, std::uint8_t* buf, std::size_t cap, RxMeta* meta) noexcept {
  auto& p = *static_cast<UdpPort*>(ctx);
  if (p.fd < 0) return error_code(Status::Unavailable);
  for (;;) {
    sockaddr_in from{};
    iovec iov{buf, cap};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(p.fd, &msg, MSG_TRUNC);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
      if (errno == EINTR) continue;
      p.stats.last_errno = errno;
      return error_code(Status::Unavailable);
    }
    const std::uint32_t ip = ntohl(from.sin_addr.s_addr);
    const std::uint16_t port = ntohs(from.sin_port);
    const UdpEndpoint* src = nullptr;
    for (std::size_t k = 0; k < p.peer_count && src == nullptr; ++k) {
      if (p.peers[k].ipv4 == ip && p.peers[k].udp_port == port) src = &p.peers[k];
    }
    if (src == nullptr || src->id == p.self.id) {
      ++p.stats.rx_unknown_source;
      continue;
    }
    if (static_cast<std::size_t>(n) > cap) {  // MSG_TRUNC: n is the datagram's real length
      ++p.stats.rx_oversize;
      return error_code(Status::NoBufs);
    }
    ++p.stats.rx_frames;
    if (meta != nullptr) {
      std::uint64_t at = udp_now(nullptr);
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          at = posix::realtime_to_monotonic_us(static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec);
        }
      }
      *meta = RxMeta{src->id, 0, at};
    }
    return static_cast<std::int32_t>(n);
  }
}

// Broadcast: one send reaches the whole team (the port repeats the datagram per member).
RadioCaps udp_caps(void*) noexcept { return RadioCaps{0, 1}; }

constexpr RadioOps kUdpOps{&udp_init, &udp_send, &udp_recv, &udp_now, &udp_caps};

}  // namespace

Status udp_add_peer(UdpPort& p, const UdpEndpoint& e) noexcept {
  if (e.id == kBroadcastId || e.udp_port == 0) return Status::InvalidArgument;
  for (std::size_t k = 0; k < p.peer_count; ++k) {
    if (p.peers[k].id == e.id) return Status::InvalidArgument;
  }
  if (p.peer_count >= kUdpMaxPeers) return Status::Full;
  p.peers[p.peer_count++] = e;
  return Status::Ok;
}

const RadioOps& posix_udp_ops() noexcept { return kUdpOps; }

void udp_close(UdpPort& p) noexcept {
  if (p.fd >= 0) ::close(p.fd);
  p.fd = -1;
}

}  // namespace eta::port
