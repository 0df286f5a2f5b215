#include "eta/port/null_port.hpp"

namespace eta::port {
namespace {
Status null_init(void*) { return Status::NotSupported; }
std::int32_t null_send(void*, std::uint16_t, const std::uint8_t*, std::size_t) {
  return error_code(Status::NotSupported);
}
std::int32_t null_recv(void*, std::uint8_t*, std::size_t, RxMeta*) {
  return error_code(Status::NotSupported);
}
std::uint64_t null_now(void*) { return 0; }
RadioCaps null_caps(void*) { return RadioCaps{0, 0}; }
constexpr RadioOps kNullOps{&null_init, &null_send, &null_recv, &null_now, &null_caps};
}  // namespace

const RadioOps& null_radio_ops() noexcept { return kNullOps; }
}  // namespace eta::port
