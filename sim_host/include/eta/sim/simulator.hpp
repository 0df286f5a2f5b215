// The host simulator: N robots, each with its own eta::planner::PlannerCore and its own port on
// the simulated Medium (or, for CGO, one MILP per communication group), over a scenario's
// ground truth. Every step: sense, plan, exchange, move along a true rectilinear path (never
// through any obstacle, known or not), check the invariants, record the metrics.
// Step s (1-based) runs from time (s-1) tau to s tau: robots sense the targets at (s-1) tau and
// report their position at s tau (the exact prediction the spec assumes); after the move,
// `covered` counts the known targets that enough robots sense at s tau.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "eta/planner/planner.hpp"
#include "eta/sim/run.hpp"

namespace eta::sim {

/// Runs one method from the scenario's initial state. @return empty on success, else why not.
std::string run_method(const Scenario& s, Method m, const SimOptions& o, MethodResult& out);

/// A robot whose planner runs outside this process (the firmware-in-the-loop team: one QEMU
/// image per robot, sim/fil.hpp): the PlannerCore calls of an ETA run, each a request to it,
/// on the simulator's own medium and ground truth, in the simulator's order. A remote side that
/// crashes, hangs or talks nonsense throws RemoteFault: the run stops with its message.
class RemoteRobot {
 public:
  virtual ~RemoteRobot() = default;
  /// `medium`: this robot's port on the simulated medium (its frames go there, and come from it).
  virtual Status init(port::Radio medium, const planner::PlannerSettings& s) = 0;
  virtual Status begin_period(std::uint16_t round, const model::Robot<Scalar>& self, const model::Rect<Scalar>& box,
                              Scalar tau) = 0;
  virtual Status observe_target(const model::Target<Scalar>& t) = 0;
  virtual Status observe_obstacle(const model::Rect<Scalar>& r) = 0;
  virtual Status observe_explored(const model::Rect<Scalar>& r) = 0;
  virtual Status share() = 0;
  virtual std::uint32_t receive() = 0;
  virtual Status plan() = 0;
  virtual Status exchange() = 0;
  virtual Status update() = 0;
  virtual model::Point<Scalar> next_position() const = 0;
  virtual const planner::Telemetry& telemetry() const = 0;
  virtual const planner::PlanInfo& info() const = 0;
  virtual Span<const std::uint8_t> claims() const = 0;
};
struct RemoteFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Makes the remote robot of scenario index i.
using RemoteFactory = std::function<std::unique_ptr<RemoteRobot>(std::size_t index)>;
/// run_method (an ETA method, not Cgo) with every robot's planner remote. A RemoteFault becomes
/// the returned error.
std::string run_method_remote(const Scenario& s, Method m, const SimOptions& o, const RemoteFactory& make,
                              MethodResult& out);

/// FNV-1a over every position after every step and the covered counts, then medium_hash (the
/// delivered frames; 0 where there is no simulated medium): same run, same hash.
std::uint64_t trace_hash(const MethodResult& r, std::uint64_t medium_hash);

}  // namespace eta::sim
