// FixedBitset<N>: N bits in 32-bit words; out-of-range indices are reported and ignored.
#pragma once
#include <cstddef>
#include <cstdint>

#include "eta/assert.hpp"

namespace eta {

template <std::size_t N>
class FixedBitset {
  static_assert(N > 0, "FixedBitset needs at least one bit");

 public:
  static constexpr std::size_t kWords = (N + 31) / 32;
  constexpr FixedBitset() noexcept = default;

  static constexpr std::size_t size() noexcept { return N; }
  void set(std::size_t i, bool value = true) noexcept {
    if (!ETA_ASSERT(i < N, ErrorCode::IndexOutOfRange)) return;
    const std::uint32_t mask = std::uint32_t{1} << (i % 32);
    if (value) {
      words_[i / 32] |= mask;
    } else {
      words_[i / 32] &= ~mask;
    }
  }
  void reset(std::size_t i) noexcept { set(i, false); }
  bool test(std::size_t i) const noexcept {
    if (!ETA_ASSERT(i < N, ErrorCode::IndexOutOfRange)) return false;
    return ((words_[i / 32] >> (i % 32)) & 1u) != 0;
  }
  void clear() noexcept {
    for (auto& w : words_) w = 0;
  }
  std::size_t count() const noexcept {
    std::size_t c = 0;
    for (std::uint32_t w : words_) c += static_cast<std::size_t>(__builtin_popcount(w));
    return c;
  }
  bool any() const noexcept { return count() != 0; }

 private:
  std::uint32_t words_[kWords]{};
};

}  // namespace eta
