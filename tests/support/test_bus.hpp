// A heap-free in-memory radio for planner and port tests (host and emulated M4): N robots,
// one inbox each; a frame reaches every other robot within min(comm) of the sender at send
// time, unless the test's filter drops it. Not the simulator's medium (sim_host/), which adds
// loss models and statistics; this one is deterministic and perfect by default.
#pragma once
#include <cstdint>
#include <cstring>

#include "eta/model/world.hpp"
#include "eta/port/radio.hpp"

namespace eta::test {

template <std::size_t N, std::size_t Depth = 64>
class TestBus {
 public:
  struct Slot {
    TestBus* bus;
    std::size_t index;
  };
  /// Returns false to drop the frame from `from` to `to`.
  using Filter = bool (*)(void* ctx, std::size_t from, std::size_t to, const std::uint8_t* frame, std::size_t len);

  TestBus() noexcept {
    for (std::size_t i = 0; i < N; ++i) slots_[i] = Slot{this, i};
  }
  void place(std::size_t i, std::uint16_t id, model::Point<float> pos, float comm) noexcept {
    ids_[i] = id;
    pos_[i] = pos;
    comm_[i] = comm;
  }
  void set_filter(Filter f, void* ctx) noexcept {
    filter_ = f;
    filter_ctx_ = ctx;
  }
  port::Radio radio(std::size_t i) noexcept { return port::Radio{&kOps, &slots_[i]}; }
  std::size_t pending(std::size_t i) const noexcept { return count_[i]; }
  /// Puts raw bytes into robot i's inbox (for malformed-frame tests).
  bool inject(std::size_t i, const std::uint8_t* frame, std::size_t len) noexcept { return push(i, frame, len, 0); }
  std::uint64_t clock_us = 0;

 private:
  static std::int32_t send(void* ctx, std::uint16_t dest, const std::uint8_t* frame, std::size_t len) {
    auto* s = static_cast<Slot*>(ctx);
    return s->bus->deliver(s->index, dest, frame, len);
  }
  static std::int32_t recv(void* ctx, std::uint8_t* buf, std::size_t cap, port::RxMeta* meta) {
    auto* s = static_cast<Slot*>(ctx);
    return s->bus->pop(s->index, buf, cap, meta);
  }
  static std::uint64_t now(void* ctx) { return static_cast<Slot*>(ctx)->bus->clock_us; }
  static port::RadioCaps caps(void*) { return port::RadioCaps{0, 1}; }
  static constexpr port::RadioOps kOps{nullptr, &send, &recv, &now, &caps};

  std::int32_t deliver(std::size_t from, std::uint16_t dest, const std::uint8_t* frame, std::size_t len) noexcept {
    if (len > 255) return port::error_code(Status::NoBufs);
    for (std::size_t to = 0; to < N; ++to) {
      if (to == from || (dest != port::kBroadcastId && dest != ids_[to])) continue;
      const float dx = pos_[to].x - pos_[from].x, dy = pos_[to].y - pos_[from].y;
      const float c = comm_[to] < comm_[from] ? comm_[to] : comm_[from];
      if (dx * dx + dy * dy > c * c) continue;
      if (filter_ != nullptr && !filter_(filter_ctx_, from, to, frame, len)) continue;
      (void)push(to, frame, len, ids_[from]);
    }
    return static_cast<std::int32_t>(len);
  }
  bool push(std::size_t i, const std::uint8_t* frame, std::size_t len, std::uint16_t sender) noexcept {
    if (count_[i] == Depth || len > 255) return false;
    const std::size_t at = (head_[i] + count_[i]) % Depth;
    std::memcpy(box_[i][at], frame, len);
    len_[i][at] = static_cast<std::uint16_t>(len);
    from_[i][at] = sender;
    ++count_[i];
    return true;
  }
  std::int32_t pop(std::size_t i, std::uint8_t* buf, std::size_t cap, port::RxMeta* meta) noexcept {
    if (count_[i] == 0) return 0;
    const std::size_t at = head_[i];
    head_[i] = (head_[i] + 1) % Depth;
    --count_[i];
    if (len_[i][at] > cap) return port::error_code(Status::NoBufs);
    std::memcpy(buf, box_[i][at], len_[i][at]);
    if (meta != nullptr) *meta = port::RxMeta{from_[i][at], 0, clock_us};
    return len_[i][at];
  }

  Slot slots_[N];
  std::uint16_t ids_[N] = {};
  model::Point<float> pos_[N] = {};
  float comm_[N] = {};
  std::uint8_t box_[N][Depth][255] = {};
  std::uint16_t len_[N][Depth] = {};
  std::uint16_t from_[N][Depth] = {};
  std::size_t head_[N] = {}, count_[N] = {};
  Filter filter_ = nullptr;
  void* filter_ctx_ = nullptr;
};

}  // namespace eta::test
