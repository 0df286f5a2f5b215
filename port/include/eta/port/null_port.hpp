// The null port: links lib/ with no radio. Every operation reports NotSupported; the clock is 0.
#pragma once
#include "eta/port/radio.hpp"

namespace eta::port {
/// The null port's operation table (it needs no context; pass nullptr).
const RadioOps& null_radio_ops() noexcept;
inline Radio null_radio() noexcept { return Radio{&null_radio_ops(), nullptr}; }
}  // namespace eta::port
