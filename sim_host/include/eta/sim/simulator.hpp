// The host simulator: N robots, each with its own eta::planner::PlannerCore and its own port on
// the simulated Medium (or, for CGO, one MILP per communication group), over a scenario's
// ground truth. Every step: sense, plan, exchange, move along a true rectilinear path (never
// through any obstacle, known or not), check the invariants, record the metrics.
// Step s (1-based) runs from time (s-1) tau to s tau: robots sense the targets at (s-1) tau and
// report their position at s tau (the exact prediction the spec assumes); after the move,
// `covered` counts the known targets that enough robots sense at s tau.
#pragma once
#include <cstdint>
#include <string>

#include "eta/sim/run.hpp"

namespace eta::sim {

/// Runs one method from the scenario's initial state. @return empty on success, else why not.
std::string run_method(const Scenario& s, Method m, const SimOptions& o, MethodResult& out);

/// FNV-1a over every position after every step and the covered counts, then medium_hash (the
/// delivered frames; 0 where there is no simulated medium): same run, same hash.
std::uint64_t trace_hash(const MethodResult& r, std::uint64_t medium_hash);

}  // namespace eta::sim
