// RingBuffer<T, N>: bounded FIFO with copy-out pop. A full buffer refuses (Status::Full) and
// counts the drop; it never blocks and never grows.
#pragma once
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "eta/status.hpp"

namespace eta {

template <typename T, std::size_t N>
class RingBuffer {
  static_assert(N > 0, "RingBuffer needs a capacity of at least 1");
  static_assert(std::is_trivially_destructible_v<T>, "RingBuffer holds plain data only");

 public:
  constexpr RingBuffer() noexcept = default;

  static constexpr std::size_t capacity() noexcept { return N; }
  std::size_t size() const noexcept { return count_; }
  bool empty() const noexcept { return count_ == 0; }
  bool full() const noexcept { return count_ == N; }
  std::uint32_t drops() const noexcept { return drops_; }  ///< pushes refused since construction

  /// @retval Status::Full no room; the element is dropped and counted.
  Status push(const T& v) noexcept {
    if (count_ == N) {
      ++drops_;
      return Status::Full;
    }
    items_[(head_ + count_) % N] = v;
    ++count_;
    return Status::Ok;
  }
  /// Copies the oldest element into out and removes it. @retval Status::Empty none.
  Status pop(T& out) noexcept {
    if (count_ == 0) return Status::Empty;
    out = items_[head_];
    head_ = (head_ + 1) % N;
    --count_;
    return Status::Ok;
  }
  void clear() noexcept { head_ = count_ = 0; }

 private:
  T items_[N]{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint32_t drops_ = 0;
};

}  // namespace eta
