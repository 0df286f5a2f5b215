// libFuzzer target: any text as a scenario file (errors must name a line, never crash).
#include <cstddef>
#include <cstdint>
#include <string>

#include "eta/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  eta::sim::Scenario s;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string err = eta::sim::parse_scenario(text, s);
  if (err.empty()) {
    eta::sim::Scenario again;  // a scenario that parses writes back to one that parses
    if (!eta::sim::parse_scenario(eta::sim::format_scenario(s), again).empty()) __builtin_trap();
  }
  return 0;
}
