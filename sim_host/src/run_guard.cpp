#include "eta/sim/run_guard.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>

#include "eta/assert.hpp"

namespace eta::sim {
namespace {

const char* g_program = "eta";
std::atomic<std::uint64_t> g_asserts{0};
volatile std::sig_atomic_t g_signal = 0;
std::chrono::steady_clock::time_point g_deadline{};
bool g_has_deadline = false;
std::string g_first_assert;

void on_assert(const AssertInfo& info) {
  std::fprintf(stderr, "%s: eta assert %s at %s:%d: the run stops after this step\n", g_program, eta::to_string(info.code),
               info.file, info.line);
  if (g_asserts.fetch_add(1) == 0) {
    g_first_assert = std::string(eta::to_string(info.code)) + " at " + info.file + ":" + std::to_string(info.line);
  }
}
void on_signal(int sig) {
  g_signal = sig;
  std::signal(sig, SIG_DFL);  // a second one ends the program at once
}

}  // namespace

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::None: return "none";
    case StopReason::Assert: return "assert";
    case StopReason::Signal: return "signal";
    case StopReason::TimeLimit: return "time_limit";
  }
  return "unknown";
}

void install_run_guard(const char* program, bool signals) {
  g_program = program;
  eta::set_assert_handler(&on_assert);
  if (signals) {
    std::signal(SIGINT, &on_signal);
    std::signal(SIGTERM, &on_signal);
  }
}

void set_time_limit(double seconds) {
  g_has_deadline = seconds > 0;
  g_deadline = std::chrono::steady_clock::now() +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

std::uint64_t assert_count() { return g_asserts.load(); }

StopReason stop_requested() {
  if (g_asserts.load() > 0) return StopReason::Assert;
  if (g_signal != 0) return StopReason::Signal;
  if (g_has_deadline && std::chrono::steady_clock::now() >= g_deadline) return StopReason::TimeLimit;
  return StopReason::None;
}

std::string first_assert() { return g_first_assert; }

}  // namespace eta::sim
