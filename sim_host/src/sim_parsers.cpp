// The option parsers of simulator.hpp: authentication keys, faults, method names.
#include <cstdlib>

#include "eta/sim/simulator.hpp"

namespace eta::sim {

std::string parse_auth_key(const std::string& hex, wire::AuthKey& out) {
  if (hex.size() != 2 * wire::kAuthKeyBytes) return "--auth-key needs 32 hex digits (128 bits)";
  for (std::size_t i = 0; i < wire::kAuthKeyBytes; ++i) {
    unsigned v = 0;
    for (std::size_t d = 0; d < 2; ++d) {
      const char c = hex[2 * i + d];
      const int x = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
      if (x < 0) return "--auth-key needs 32 hex digits (128 bits)";
      v = v * 16 + static_cast<unsigned>(x);
    }
    out.bytes[i] = static_cast<std::uint8_t>(v);
  }
  return "";
}

wire::AuthKey simulation_key(std::uint64_t seed) {
  wire::AuthKey k;
  for (std::size_t i = 0; i < wire::kAuthKeyBytes; ++i) {
    k.bytes[i] = static_cast<std::uint8_t>(uniform(seed, 0xA117u, i, 0, 0) * 256.0);
  }
  return k;
}

std::string parse_fault(const std::string& spec, Fault& out) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return "bad fault '" + spec + "' (expected KIND:ID@STEP or skew:ID)";
  const std::string kind = spec.substr(0, colon), rest = spec.substr(colon + 1);
  Fault f;
  if (kind == "crash") f.kind = Fault::Crash;
  else if (kind == "restart") f.kind = Fault::Restart;
  else if (kind == "silent") f.kind = Fault::Silent;
  else if (kind == "skew") f.kind = Fault::Skew;
  else return "unknown fault '" + kind + "' (crash, restart, silent, skew)";
  const auto at = rest.find('@');
  char* end = nullptr;
  const std::string id = rest.substr(0, at);
  const long v = std::strtol(id.c_str(), &end, 10);
  if (id.empty() || *end != '\0' || v < 0 || v > 65534) return "fault: bad robot id in '" + spec + "'";
  f.robot = static_cast<std::uint16_t>(v);
  if (f.kind != Fault::Skew) {
    if (at == std::string::npos) return "fault: expected " + kind + ":ID@STEP";
    const std::string st = rest.substr(at + 1);
    const long step = std::strtol(st.c_str(), &end, 10);
    if (st.empty() || *end != '\0' || step < 1) return "fault: bad step in '" + spec + "'";
    f.step = static_cast<int>(step);
  } else if (at != std::string::npos) {
    return "fault: skew takes no step (skew:ID)";
  }
  out = f;
  return "";
}

const char* method_name(Method m) {
  switch (m) {
    case Method::Cgo: return "cgo";
    case Method::Int: return "int";
    case Method::Dir: return "dir";
    case Method::IntDir: return "intdir";
    case Method::IntDirTgt: return "intdirtgt";
  }
  return "unknown";
}

bool parse_method(const std::string& s, Method& m) {
  for (Method c : {Method::Cgo, Method::Int, Method::Dir, Method::IntDir, Method::IntDirTgt}) {
    if (s == method_name(c)) {
      m = c;
      return true;
    }
  }
  return false;
}

}  // namespace eta::sim
