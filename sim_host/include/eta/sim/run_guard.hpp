// Nothing of a run is lost: how a host tool stops a run early and still reports it.
//
// install_run_guard() gives the tool eta's assert handler (and, for a tool that runs steps,
// SIGINT / SIGTERM handlers: the first signal asks for the stop, a second one ends the program at
// once, as without a handler). A failed
// eta check prints "PROGRAM: eta assert CODE at FILE:LINE" to stderr at once; the library then
// returns its safe value (assert.hpp) and the run stops at the end of the step, which is not
// recorded (its results are suspect). A signal or the time limit stops the run after the step
// under way, which is recorded. The tool then writes the tables and JSON of the finished steps,
// marked partial, and exits with kExitStopped.
#pragma once
#include <cstdint>
#include <string>

namespace eta::sim {

/// The exit status of a tool whose run stopped early (assert, signal, time limit).
inline constexpr int kExitStopped = 4;

enum class StopReason { None, Assert, Signal, TimeLimit };
const char* to_string(StopReason r);

/// Installs the handlers for `program` (its name in messages). Call once, at the start of main.
/// `signals`: also catch SIGINT / SIGTERM (only a tool that checks stop_requested() between steps;
/// a tool that does not, or that has its own handling, leaves them to end it).
void install_run_guard(const char* program, bool signals = true);
/// Stops runs once `seconds` of wall-clock time have passed since this call (0: no limit).
void set_time_limit(double seconds);
/// Asserts reported since the program started (a step compares it before and after).
std::uint64_t assert_count();
/// Why the run should stop now (None: go on). Checked at step boundaries.
StopReason stop_requested();
/// The first assert's text ("container_full at lib/...:32"), empty when none fired.
std::string first_assert();

}  // namespace eta::sim
