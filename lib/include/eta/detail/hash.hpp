// FNV-1a, the one non-cryptographic hash of eta (trace hashes, the determinism digest, the
// configuration fingerprint, the pump's cycle detection). Not for authentication: frames are
// tagged with SipHash (eta/wire/auth.hpp).
#pragma once
#include <cstddef>
#include <cstdint>

namespace eta::detail {

template <typename U>
struct FnvParameters;
template <>
struct FnvParameters<std::uint32_t> {
  static constexpr std::uint32_t kOffset = 2166136261u;
  static constexpr std::uint32_t kPrime = 16777619u;
};
template <>
struct FnvParameters<std::uint64_t> {
  static constexpr std::uint64_t kOffset = 1469598103934665603ull;
  static constexpr std::uint64_t kPrime = 1099511628211ull;
};

/// FNV-1a state of width U (std::uint32_t or std::uint64_t).
template <typename U>
struct Fnv1a {
  U value = FnvParameters<U>::kOffset;

  /// One octet: the FNV-1a step.
  constexpr void byte(std::uint8_t b) noexcept {
    value ^= b;
    value *= FnvParameters<U>::kPrime;
  }
  /// n octets in memory order.
  void bytes(const void* data, std::size_t n) noexcept {
    const auto* b = static_cast<const std::uint8_t*>(data);
    for (std::size_t i = 0; i < n; ++i) byte(b[i]);
  }
  /// The low 32 bits of w as four octets, least significant first (the same on every target).
  constexpr void word_le(std::uint32_t w) noexcept {
    for (int i = 0; i < 4; ++i) byte(static_cast<std::uint8_t>(w >> (8 * i)));
  }
  /// One step over a whole value (XOR, then multiply): a cheap combination of values that are
  /// themselves hashes or small ids; not the byte-wise FNV-1a of v.
  constexpr void mix(U v) noexcept {
    value ^= v;
    value *= FnvParameters<U>::kPrime;
  }
};

using Fnv1a32 = Fnv1a<std::uint32_t>;
using Fnv1a64 = Fnv1a<std::uint64_t>;

}  // namespace eta::detail
