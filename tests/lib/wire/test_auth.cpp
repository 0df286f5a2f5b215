#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>

#include "eta/wire/auth.hpp"
#include "eta/wire/codec.hpp"

using namespace eta::wire;

namespace {

AuthKey reference_key() {  // 00 01 .. 0f: the key of SipHash's published vectors
  AuthKey k;
  for (std::uint8_t i = 0; i < kAuthKeyBytes; ++i) k.bytes[i] = i;
  return k;
}

/// An authenticated State frame from sender 3 (seq 9, round 4) into buf; returns its length.
std::size_t state_frame(std::uint8_t* buf, std::size_t mtu, const AuthKey* key) {
  FrameWriter w(buf, mtu, key);
  w.begin(Header{kVersion, MsgType::State, 3, 9, 4});
  REQUIRE(w.put_state(StateMsg{{1.5f, -2.25f}, 1, 1.5f, 4}));
  return w.finish();
}

/// Rewrites the CRC after a change, as an attacker who knows the format would.
void fix_crc(std::uint8_t* f, std::size_t len) {
  const std::uint16_t c = crc16(f, len - kCrcBytes);
  f[len - 2] = static_cast<std::uint8_t>(c & 0xFF);
  f[len - 1] = static_cast<std::uint8_t>(c >> 8);
}

}  // namespace

TEST_SUITE("wire") {
  TEST_CASE("SipHash-2-4 gives its authors' reference outputs") {
    // Key 00..0f, message 00 01 .. (n - 1), n = 0..15 (the reference implementation's vectors).
    const std::uint64_t expected[16] = {
        0x726FDB47DD0E0E31ull, 0x74F839C593DC67FDull, 0x0D6C8009D9A94F5Aull, 0x85676696D7FB7E2Dull,
        0xCF2794E0277187B7ull, 0x18765564CD99A68Dull, 0xCBC9466E58FEE3CEull, 0xAB0200F58B01D137ull,
        0x93F5F5799A932462ull, 0x9E0082DF0BA9E4B0ull, 0x7A5DBBC594DDB9F3ull, 0xF4B32F46226BADA7ull,
        0x751E8FBC860EE5FBull, 0x14EA5627C0843D90ull, 0xF723CA908E7AF2EEull, 0xA129CA6149BE45E5ull};
    const AuthKey key = reference_key();
    std::uint8_t msg[16];
    for (std::uint8_t i = 0; i < 16; ++i) msg[i] = i;
    for (std::size_t n = 0; n < 16; ++n) {
      CAPTURE(n);
      CHECK(siphash24(key, msg, n) == expected[n]);
    }
    std::uint8_t tag[kTagBytes];
    make_tag(key, msg, 15, tag);
    CHECK(tag[0] == 0xE5);  // little-endian: the low byte first
    CHECK(tag[7] == 0xA1);
    CHECK(tag_matches(key, msg, 15, tag));
    tag[3] ^= 1;
    CHECK_FALSE(tag_matches(key, msg, 15, tag));
  }

  TEST_CASE("an authenticated frame: the tag covers every header and payload bit, under the team's key only") {
    const AuthKey key = reference_key();
    AuthKey other = key;
    other.bytes[15] ^= 0x80;
    std::uint8_t f[64];
    const std::size_t len = state_frame(f, eta::kMtu, &key);
    CHECK(len == kHeaderBytes + kStatePayloadBytes + kTagBytes + kCrcBytes);
    CHECK(f[0] == kVersionAuth);
    FrameView v;
    REQUIRE(parse_frame(f, len, v) == Drop::None);
    CHECK(v.payload_len == kStatePayloadBytes);
    CHECK(authentic(v, key));
    CHECK_FALSE(authentic(v, other));
    StateMsg s;
    REQUIRE(decode_state(v, s) == Drop::None);
    CHECK(s.pos.x == 1.5f);
    // Any bit of the header, the payload or the tag flipped (CRC rewritten): parsed, not authentic.
    for (std::size_t bit = 8; bit < (len - kCrcBytes) * 8; ++bit) {  // from byte 1: version 2 stays
      std::uint8_t g[64];
      std::memcpy(g, f, len);
      g[bit / 8] = static_cast<std::uint8_t>(g[bit / 8] ^ (1u << (bit % 8)));
      fix_crc(g, len);
      FrameView w;
      if (parse_frame(g, len, w) != Drop::None) continue;  // e.g. the type byte made unknown
      CAPTURE(bit);
      CHECK_FALSE(authentic(w, key));
    }
    // A plain frame is never authentic; the same State as a plain frame is 8 bytes shorter.
    std::uint8_t p[64];
    const std::size_t plain = state_frame(p, eta::kMtu, nullptr);
    CHECK(plain + kTagBytes == len);
    REQUIRE(parse_frame(p, plain, v) == Drop::None);
    CHECK_FALSE(authentic(v, key));
    // A plain frame relabelled as authenticated has no room for a tag or is not authentic.
    p[0] = kVersionAuth;
    fix_crc(p, plain);
    const Drop d = parse_frame(p, plain, v);
    CHECK((d != Drop::None || !authentic(v, key)));
  }

  TEST_CASE("the MTU budget of an authenticated frame: what still fits") {
    const AuthKey key = reference_key();
    std::uint8_t f[256];
    // Counts the list items of one kind that fit one frame of the default MTU, with and without a tag.
    auto fit = [&](const AuthKey* k, int kind) {
      FrameWriter w(f, eta::kMtu, k);
      w.begin(Header{kVersion, kind == 2 ? MsgType::Directive : kind == 3 ? MsgType::Assignment : MsgType::Observation, 1, 1, 1});
      REQUIRE((kind == 2 ? w.begin_directives(ScoreTag{}) : w.begin_list()));
      std::size_t n = 0;
      for (;;) {
        ObsItem t;
        t.kind = kind == 1 ? ObsItem::Obstacle : ObsItem::Target;
        t.a = Pt{1, 1};
        t.b = Pt{2, 2};
        const bool ok = kind == 2 ? w.put_directive(DirectiveEntry{2, {1, 1}})
                        : kind == 3 ? w.put_assignment(static_cast<std::uint8_t>(n))
                                    : w.put_obs(t);
        if (!ok) break;
        ++n;
      }
      CHECK(w.finish() <= eta::kMtu);
      return n;
    };
    // kPayloadBytes (22 at MTU 32) without a tag, 8 less with one.
    CHECK(fit(nullptr, 0) == (kPayloadBytes - kListHeadBytes) / kTargetItemBytes);
    CHECK(fit(&key, 0) == (kPayloadBytes - kTagBytes - kListHeadBytes) / kTargetItemBytes);
    CHECK(fit(&key, 1) == (kPayloadBytes - kTagBytes - kListHeadBytes) / kRectItemBytes);
    CHECK(fit(&key, 2) == (kPayloadBytes - kTagBytes - kDirectiveHeadBytes) / kDirectiveEntryBytes);
    CHECK(fit(&key, 3) == kPayloadBytes - kTagBytes - kListHeadBytes);
    CHECK(fit(&key, 2) >= 1);  // kMinMtuAuth <= eta::kMtu: every message still goes
    CHECK(kMinMtuAuth <= eta::kMtu);
  }
}
