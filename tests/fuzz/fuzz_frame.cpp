// libFuzzer target: any bytes as a received frame, through the decoder and through the receive
// path of two planners, one that authenticates and one that does not (each must count and drop
// what it cannot use, never crash; the authenticating one must accept nothing without the key).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "eta/planner/planner.hpp"
#include "eta/wire/codec.hpp"

namespace {
struct OneFrame {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  bool served = false;
};
OneFrame g_frame;
std::int32_t fz_send(void*, std::uint16_t, const std::uint8_t*, std::size_t len) { return static_cast<std::int32_t>(len); }
std::int32_t fz_recv(void* ctx, std::uint8_t* buf, std::size_t cap, eta::port::RxMeta* meta) {
  auto* f = static_cast<OneFrame*>(ctx);
  if (f->served) return 0;
  f->served = true;
  if (f->size > cap) return eta::port::error_code(eta::Status::NoBufs);
  std::memcpy(buf, f->data, f->size);
  if (meta != nullptr) *meta = eta::port::RxMeta{1, 0, 0};
  return static_cast<std::int32_t>(f->size);
}
std::uint64_t fz_now(void*) { return 0; }
eta::port::RadioCaps fz_caps(void*) { return eta::port::RadioCaps{0, 1}; }
constexpr eta::port::RadioOps kOps{nullptr, &fz_send, &fz_recv, &fz_now, &fz_caps};
eta::planner::Planner<eta::planner::DefaultConfig> g_planner, g_auth_planner;
bool g_ready = false;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace eta::wire;
  FrameView f;
  if (parse_frame(data, size, f) == Drop::None) {
    StateMsg st;
    ObsItem items[64];
    DirectiveEntry d[64];
    ScoreTag tag;
    std::uint8_t ids[64];
    std::size_t n = 0;
    (void)decode_state(f, st);
    (void)decode_observations(f, items, 64, n);
    (void)decode_directives(f, tag, d, 64, n);
    (void)decode_assignment(f, ids, 64, n);
  }
  if (!g_ready) {
    eta::planner::PlannerSettings auth;
    auth.authenticate = true;
    for (std::uint8_t i = 0; i < kAuthKeyBytes; ++i) auth.key.bytes[i] = static_cast<std::uint8_t>(0xC3 ^ i);
    g_ready = g_planner.init(eta::port::Radio{&kOps, &g_frame}, eta::planner::PlannerSettings{}) == eta::Status::Ok &&
              g_auth_planner.init(eta::port::Radio{&kOps, &g_frame}, auth) == eta::Status::Ok;
  }
  // The frame arrives in round 1 (the round of most seeds): state, knowledge, claims.
  using T = eta::Scalar;
  if (g_planner.begin_period(1, eta::model::Robot<T>{0, {1, 1}, 1, 1, 4}, eta::model::Rect<T>{{0, 0}, {12, 12}}, 4) !=
      eta::Status::Ok) {
    __builtin_trap();
  }
  g_frame = OneFrame{data, size, false};
  (void)g_planner.receive();
  if (g_auth_planner.begin_period(1, eta::model::Robot<T>{0, {1, 1}, 1, 1, 4}, eta::model::Rect<T>{{0, 0}, {12, 12}}, 4) !=
      eta::Status::Ok) {
    __builtin_trap();
  }
  g_frame = OneFrame{data, size, false};
  if (g_auth_planner.receive() != 0) __builtin_trap();  // a 2^-64 chance of a right tag: never, in practice
  return 0;
}
