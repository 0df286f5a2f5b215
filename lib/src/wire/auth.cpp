#include "eta/wire/auth.hpp"

namespace eta::wire {
namespace {

constexpr std::uint64_t rotl(std::uint64_t x, unsigned b) noexcept { return (x << b) | (x >> (64u - b)); }

std::uint64_t load64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < 8; ++i) v |= std::uint64_t{p[i]} << (8u * i);
  return v;
}

struct State {
  std::uint64_t v0, v1, v2, v3;
  void round() noexcept {
    v0 += v1;
    v1 = rotl(v1, 13);
    v1 ^= v0;
    v0 = rotl(v0, 32);
    v2 += v3;
    v3 = rotl(v3, 16);
    v3 ^= v2;
    v0 += v3;
    v3 = rotl(v3, 21);
    v3 ^= v0;
    v2 += v1;
    v1 = rotl(v1, 17);
    v1 ^= v2;
    v2 = rotl(v2, 32);
  }
  void absorb(std::uint64_t m) noexcept {
    v3 ^= m;
    round();
    round();  // c = 2
    v0 ^= m;
  }
};

}  // namespace

std::uint64_t siphash24(const AuthKey& key, const std::uint8_t* data, std::size_t len) noexcept {
  const std::uint64_t k0 = load64(key.bytes), k1 = load64(key.bytes + 8);
  State s{k0 ^ 0x736f6d6570736575ull, k1 ^ 0x646f72616e646f6dull, k0 ^ 0x6c7967656e657261ull, k1 ^ 0x7465646279746573ull};
  const std::size_t whole = len - len % 8;
  for (std::size_t i = 0; i < whole; i += 8) s.absorb(load64(data + i));
  std::uint64_t last = static_cast<std::uint64_t>(len & 0xFFu) << 56u;
  for (std::size_t i = whole; i < len; ++i) last |= std::uint64_t{data[i]} << (8u * (i - whole));
  s.absorb(last);
  s.v2 ^= 0xFFu;
  for (int i = 0; i < 4; ++i) s.round();  // d = 4
  return s.v0 ^ s.v1 ^ s.v2 ^ s.v3;
}

void make_tag(const AuthKey& key, const std::uint8_t* data, std::size_t len, std::uint8_t* tag) noexcept {
  const std::uint64_t h = siphash24(key, data, len);
  for (unsigned i = 0; i < kTagBytes; ++i) tag[i] = static_cast<std::uint8_t>((h >> (8u * i)) & 0xFFu);
}

bool tag_matches(const AuthKey& key, const std::uint8_t* data, std::size_t len, const std::uint8_t* tag) noexcept {
  std::uint8_t want[kTagBytes];
  make_tag(key, data, len, want);
  unsigned diff = 0;
  for (unsigned i = 0; i < kTagBytes; ++i) diff |= static_cast<unsigned>(want[i] ^ tag[i]);
  return diff == 0;
}

}  // namespace eta::wire
