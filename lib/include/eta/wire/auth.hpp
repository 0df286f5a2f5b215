// Frame authentication: SipHash-2-4 (Aumasson & Bernstein, 2012), a keyed 64-bit MAC with a
// 128-bit key, fast on short messages (a 32-byte frame is a few hundred instructions on an M4).
// A team shares one key, provisioned through the planner's settings (never sent in a frame).
// An authenticated frame (wire::kVersionAuth) carries the MAC of everything before it (header and
// payload: version, type, sender, sequence and round are all covered) as an 8-byte tag, then the
// CRC: the CRC still tells noise (Drop::Corrupt) from forgery (Drop::Auth).
#pragma once
#include <cstddef>
#include <cstdint>

namespace eta::wire {

inline constexpr std::size_t kAuthKeyBytes = 16;
inline constexpr std::size_t kTagBytes = 8;

/// A team key: 128 bits, little-endian k0 = bytes 0-7, k1 = bytes 8-15 (SipHash's convention).
struct AuthKey {
  std::uint8_t bytes[kAuthKeyBytes] = {};
};

/// SipHash-2-4 of data[0, len) under key.
std::uint64_t siphash24(const AuthKey& key, const std::uint8_t* data, std::size_t len) noexcept;

/// Writes the tag of data[0, len) (little-endian, kTagBytes) to tag.
void make_tag(const AuthKey& key, const std::uint8_t* data, std::size_t len, std::uint8_t* tag) noexcept;
/// True when tag is data's tag under key (compares every byte, whatever the first difference).
bool tag_matches(const AuthKey& key, const std::uint8_t* data, std::size_t len, const std::uint8_t* tag) noexcept;

}  // namespace eta::wire
