#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "eta/wire/codec.hpp"

using namespace eta::wire;

namespace {

constexpr float kPosTol = 0.5f / kPositionScale + 1e-6f;
constexpr float kRangeTol = 0.5f / kRangeScale + 1e-6f;

/// Every frame of one message kind for a given MTU, built the way a sender splits content.
struct Frames {
  std::uint8_t data[64][256];
  std::size_t len[64];
  std::size_t count = 0;
};

ObsItem sample_item(std::size_t k) {
  ObsItem it;
  it.kind = static_cast<ObsItem::Kind>(1 + k % 3);
  it.id = static_cast<std::uint8_t>(k);
  it.required = static_cast<std::uint8_t>(1 + k % 2);
  it.a = Pt{-3.25f + 0.37f * static_cast<float>(k), 11.5f - 0.21f * static_cast<float>(k)};
  it.b = Pt{it.a.x + 1.5f, it.a.y + 0.75f};
  return it;
}

void split_observations(std::size_t mtu, const ObsItem* items, std::size_t n, Frames& out) {
  std::size_t next = 0;
  std::uint16_t seq = 65530;  // wraps during the message
  while (next < n) {
    REQUIRE(out.count < 64);
    FrameWriter w(out.data[out.count], mtu);
    w.begin(Header{kVersion, MsgType::Observation, 7, seq++, 3});
    REQUIRE(w.begin_list());
    while (next < n && w.put_obs(items[next])) ++next;
    REQUIRE(w.items() > 0);  // every MTU >= kMinMtu carries at least one item
    out.len[out.count++] = w.finish();
  }
}

void all_frames(std::size_t mtu, Frames& f) {
  ObsItem items[40];
  for (std::size_t k = 0; k < 40; ++k) items[k] = sample_item(k);
  split_observations(mtu, items, 40, f);
  {
    FrameWriter w(f.data[f.count], mtu);
    w.begin(Header{kVersion, MsgType::State, 200, 1, 9});
    REQUIRE(w.put_state(StateMsg{Pt{1.5f, -2.25f}, 1.25f, 1.75f, 4.0f}));
    f.len[f.count++] = w.finish();
  }
  {
    FrameWriter w(f.data[f.count], mtu);
    w.begin(Header{kVersion, MsgType::Intention, 200, 2, 9});
    REQUIRE(w.put_state(StateMsg{Pt{10.125f, 0.5f}, 2.0f, 1.0f, 4.0f}));
    f.len[f.count++] = w.finish();
  }
  std::size_t next = 0;
  while (next < 4) {
    FrameWriter w(f.data[f.count], mtu);
    w.begin(Header{kVersion, MsgType::Directive, 200, static_cast<std::uint16_t>(3 + next), 9});
    REQUIRE(w.begin_directives(ScoreTag{3, 6, 2, 9}));
    while (next < 4 && w.put_directive(DirectiveEntry{static_cast<std::uint8_t>(next + 1),
                                                      Pt{static_cast<float>(next), 2.0f}})) {
      ++next;
    }
    REQUIRE(w.items() > 0);
    f.len[f.count++] = w.finish();
  }
  {
    FrameWriter w(f.data[f.count], mtu);
    w.begin(Header{kVersion, MsgType::Assignment, 200, 9, 9});
    REQUIRE(w.begin_list());
    for (std::uint8_t id = 0; id < 5; ++id) {
      if (!w.put_assignment(static_cast<std::uint8_t>(id * 2))) break;
    }
    f.len[f.count++] = w.finish();
  }
}

}  // namespace

TEST_SUITE("wire") {
  TEST_CASE("CRC-16/CCITT-FALSE check value and wrap-safe sequence comparison") {
    const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    CHECK(crc16(check, 9) == 0x29B1);
    CHECK(seq_newer(1, 0));
    CHECK(seq_newer(0, 65535));
    CHECK_FALSE(seq_newer(65535, 0));
    CHECK_FALSE(seq_newer(5, 5));
    CHECK(seq_newer(0x7FFF, 0));
    CHECK_FALSE(seq_newer(0x8000, 0));
  }

  TEST_CASE("round trip of every message type at every MTU from the minimum to 255") {
    static Frames f;
    for (std::size_t mtu = kMinMtu; mtu <= 255; ++mtu) {
      f.count = 0;
      all_frames(mtu, f);
      std::size_t obs_seen = 0, directives_seen = 0;
      for (std::size_t i = 0; i < f.count; ++i) {
        CHECK(f.len[i] <= mtu);
        FrameView v;
        REQUIRE(parse_frame(f.data[i], f.len[i], v) == Drop::None);
        switch (v.header.type) {
          case MsgType::Observation: {
            ObsItem got[40];
            std::size_t n = 0;
            REQUIRE(decode_observations(v, got, 40, n) == Drop::None);
            for (std::size_t k = 0; k < n; ++k) {
              const ObsItem want = sample_item(obs_seen + k);
              CHECK(got[k].kind == want.kind);
              CHECK(std::fabs(got[k].a.x - want.a.x) <= kPosTol);
              CHECK(std::fabs(got[k].a.y - want.a.y) <= kPosTol);
              if (want.kind == ObsItem::Target) {
                CHECK(got[k].id == want.id);
                CHECK(got[k].required == want.required);
              } else {
                CHECK(std::fabs(got[k].b.x - want.b.x) <= kPosTol);
                CHECK(std::fabs(got[k].b.y - want.b.y) <= kPosTol);
              }
            }
            obs_seen += n;
            CHECK(v.header.sender == 7);
            CHECK(v.header.round == 3);
            break;
          }
          case MsgType::State: {
            StateMsg s;
            REQUIRE(decode_state(v, s) == Drop::None);
            CHECK(std::fabs(s.pos.x - 1.5f) <= kPosTol);
            CHECK(std::fabs(s.pos.y + 2.25f) <= kPosTol);
            CHECK(std::fabs(s.speed - 1.25f) <= kRangeTol);
            CHECK(std::fabs(s.sensing - 1.75f) <= kRangeTol);
            CHECK(std::fabs(s.comm - 4.0f) <= kRangeTol);
            break;
          }
          case MsgType::Intention: {
            StateMsg s;
            REQUIRE(decode_state(v, s) == Drop::None);
            CHECK(std::fabs(s.pos.x - 10.125f) <= kPosTol);
            CHECK(std::fabs(s.pos.y - 0.5f) <= kPosTol);
            CHECK(std::fabs(s.speed - 2.0f) <= kRangeTol);
            break;
          }
          case MsgType::Directive: {
            ScoreTag s;
            DirectiveEntry d[8];
            std::size_t n = 0;
            REQUIRE(decode_directives(v, s, d, 8, n) == Drop::None);
            CHECK(s.covered == 3);
            CHECK(s.outside == 9);
            for (std::size_t k = 0; k < n; ++k) {
              CHECK(d[k].to == directives_seen + k + 1);
              CHECK(std::fabs(d[k].pos.x - static_cast<float>(directives_seen + k)) <= kPosTol);
            }
            directives_seen += n;
            break;
          }
          case MsgType::Assignment: {
            std::uint8_t ids[8];
            std::size_t n = 0;
            REQUIRE(decode_assignment(v, ids, 8, n) == Drop::None);
            CHECK(n >= 1);
            for (std::size_t k = 0; k < n; ++k) CHECK(ids[k] == 2 * k);
            break;
          }
        }
      }
      CHECK(obs_seen == 40);
      CHECK(directives_seen == 4);
    }
  }

  TEST_CASE("every single-bit flip and every truncation is rejected") {
    static Frames f;
    const std::size_t mtus[] = {kMinMtu, 32, 64, 255};
    for (std::size_t mtu : mtus) {
      f.count = 0;
      all_frames(mtu, f);
      for (std::size_t i = 0; i < f.count; ++i) {
        std::uint8_t buf[256];
        for (std::size_t bit = 0; bit < f.len[i] * 8; ++bit) {
          std::memcpy(buf, f.data[i], f.len[i]);
          buf[bit / 8] = static_cast<std::uint8_t>(buf[bit / 8] ^ (1u << (bit % 8)));
          FrameView v;
          CHECK(parse_frame(buf, f.len[i], v) == Drop::Corrupt);
        }
        for (std::size_t len = 0; len < f.len[i]; ++len) {
          FrameView v;
          CHECK(parse_frame(f.data[i], len, v) != Drop::None);
        }
      }
    }
  }

  TEST_CASE("unknown version and type, inconsistent payloads, out-of-range values") {
    std::uint8_t buf[64];
    FrameWriter w(buf, sizeof buf);
    w.begin(Header{3, MsgType::State, 1, 1, 1});  // 1 plain, 2 authenticated
    REQUIRE(w.put_state(StateMsg{Pt{0, 0}, 1, 1, 1}));
    FrameView v;
    CHECK(parse_frame(buf, w.finish(), v) == Drop::Version);
    w.begin(Header{kVersion, static_cast<MsgType>(9), 1, 1, 1});
    CHECK(parse_frame(buf, w.finish(), v) == Drop::Type);
    // A list whose count claims more than the payload holds.
    w.begin(Header{kVersion, MsgType::Assignment, 1, 1, 1});
    REQUIRE(w.begin_list());
    REQUIRE(w.put_assignment(4));
    buf[kHeaderBytes] = 3;
    std::size_t len = w.finish();
    REQUIRE(parse_frame(buf, len, v) == Drop::None);
    std::uint8_t ids[4];
    std::size_t n = 0;
    CHECK(decode_assignment(v, ids, 4, n) == Drop::Malformed);
    // An observation with an unknown tag; a rectangle with lo >= hi.
    w.begin(Header{kVersion, MsgType::Observation, 1, 2, 1});
    REQUIRE(w.begin_list());
    ObsItem rect;
    rect.kind = ObsItem::Obstacle;
    rect.a = Pt{1, 1};
    rect.b = Pt{2, 2};
    REQUIRE(w.put_obs(rect));
    buf[kHeaderBytes + 1] = 7;
    len = w.finish();
    REQUIRE(parse_frame(buf, len, v) == Drop::None);
    ObsItem got[2];
    CHECK(decode_observations(v, got, 2, n) == Drop::Malformed);
    w.begin(Header{kVersion, MsgType::Observation, 1, 3, 1});
    REQUIRE(w.begin_list());
    rect.b = Pt{1, 2};
    REQUIRE(w.put_obs(rect));  // the writer encodes what it is given ...
    len = w.finish();
    REQUIRE(parse_frame(buf, len, v) == Drop::None);
    CHECK(decode_observations(v, got, 2, n) == Drop::Malformed);  // ... the reader refuses it
    // Out of the fixed-point range or not finite: the writer refuses and writes nothing.
    w.begin(Header{kVersion, MsgType::Intention, 1, 4, 1});
    CHECK_FALSE(w.put_state(StateMsg{Pt{300.0f, 0.0f}, 1, 1, 1}));
    CHECK_FALSE(w.put_state(StateMsg{Pt{std::nanf(""), 0.0f}, 1, 1, 1}));
    CHECK_FALSE(w.put_state(StateMsg{Pt{0, 0}, -1, 1, 1}));  // negative speed
    CHECK_FALSE(w.put_state(StateMsg{Pt{0, 0}, 1, 0, 1}));   // zero sensing range
    CHECK(w.put_state(StateMsg{Pt{-255.0f, 255.0f}, 1, 1, 1}));
    // A list item without begin_list, and more items than the caller's capacity.
    w.begin(Header{kVersion, MsgType::Assignment, 1, 5, 1});
    CHECK_FALSE(w.put_assignment(1));
    REQUIRE(w.begin_list());
    for (std::uint8_t id = 0; id < 6; ++id) REQUIRE(w.put_assignment(id));
    len = w.finish();
    REQUIRE(parse_frame(buf, len, v) == Drop::None);
    CHECK(decode_assignment(v, ids, 4, n) == Drop::Overflow);
    CHECK(n == 6);
  }

  TEST_CASE("replay window: duplicates and stale frames, across the 16-bit wrap") {
    ReplayWindow r;
    CHECK(r.accept(65534) == Drop::None);
    CHECK(r.accept(65534) == Drop::Duplicate);
    CHECK(r.accept(1) == Drop::None);       // wrapped: newer
    CHECK(r.accept(65535) == Drop::None);   // late but inside the window, not seen yet
    CHECK(r.accept(65535) == Drop::Duplicate);
    CHECK(r.accept(0) == Drop::None);
    CHECK(r.accept(40) == Drop::None);
    CHECK(r.accept(5) == Drop::Stale);      // 35 behind the newest
    CHECK(r.accept(39) == Drop::None);
    CHECK(r.accept(39) == Drop::Duplicate);
    r.reset();
    CHECK(r.accept(5) == Drop::None);
  }
}
