// Private to sim_host/src: what the CGO run (cgo_run.cpp), the ETA run (eta_run.cpp) and the
// planner recording (recording.cpp) share; simulator.cpp holds the entry points (run_method,
// run_method_remote), sim_parsers.cpp the option parsers of simulator.hpp.
#pragma once
#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "eta/model/cgo.hpp"
#include "eta/planner/planner.hpp"
#include "eta/sim/milp_io.hpp"
#include "eta/sim/run_guard.hpp"
#include "eta/sim/simulator.hpp"
#include "eta/sim/truth.hpp"

namespace eta::sim::internal {

using T = eta::Scalar;
using TP = model::Point<T>;
using TR = model::Rect<T>;

// CGO's solver memory (host: megabytes are fine) holds the largest MILP of any group the library
// accepts: formulation_size() of ETA_MAX_ROBOTS robots with every world capacity full, for C over
// up to kCgoHops links, the most hops whose problem the solver's 16-bit indices address (6 with
// the default config.hpp). A group that still does not fit (more hops) is reported, not solved.
// One local-problem memory (LocalMemory in truth.hpp) is shared by every robot's planner, which
// use it one call at a time.
constexpr bool solver_addresses(const milp::ProblemSize& s) {
  return s.rows < milp::kKernelBit && s.rows + s.cols < milp::kNoIndex && s.nnz <= milp::kNoIndex;
}
constexpr milp::ProblemSize cgo_size(std::size_t hops) {
  return model::formulation_size(kMaxRobots, kMaxTargets, kMaxObstacles, kMaxExplored, hops, model::kFrontiersPerRobot * kMaxRobots);
}
constexpr std::size_t largest_cgo_hops() {
  std::size_t h = 1;
  while (h + 1 < kMaxRobots && solver_addresses(cgo_size(h + 1))) ++h;
  return h;
}
constexpr std::size_t kCgoHops = largest_cgo_hops();
constexpr milp::ProblemSize kCgoSize = solver_addresses(cgo_size(kCgoHops))
                                           ? cgo_size(kCgoHops)
                                           : milp::ProblemSize{milp::kKernelBit - 1, milp::kNoIndex - milp::kKernelBit, milp::kNoIndex};
constexpr std::size_t kCgoRows = kCgoSize.rows, kCgoCols = kCgoSize.cols, kCgoNnz = kCgoSize.nnz, kCgoNodes = 8192;
/// Scorings of the position search per heuristic call of a group solve (the planner's: 500).
constexpr std::uint32_t kCgoSearchEvaluations = 2000;

struct CgoMemory {
  milp::Problem<T, kCgoRows, kCgoCols, kCgoNnz> problem;
  milp::Workspace<T, kCgoRows, kCgoCols, kCgoNnz, kCgoNodes> workspace;
  model::PathWorkspace<T> paths;
  model::StartWorkspace<T, kCgoCols, kCgoNnz> start;
};

inline double now_us() {
  using namespace std::chrono;
  return static_cast<double>(duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count()) / 1000.0;
}

inline std::string export_problem(const std::string& dir, const std::string& name, const milp::ProblemView<T>& p) {
  if (dir.empty()) return "";
  std::ofstream f(dir + "/" + name + ".mps");
  if (!f) return "cannot write " + dir + "/" + name + ".mps";
  write_mps(p, f);
  return "";
}

/// What a step adds to a MethodResult besides its StepRecord, and the asserts before it.
struct StepMark {
  std::uint64_t asserts;
  std::size_t plan_calls, solves, warnings;
};
/// At the start of a step (and the injected assert of SimOptions::inject_assert_step).
StepMark begin_guarded_step(const SimOptions& o, int step, const MethodResult& out);
/// After a step: true when the run stops here (run_guard.hpp). A step during which an assert
/// fired is not kept (nor its timings, solves and warnings); one that a signal or the time
/// limit ends is.
bool stop_after_step(MethodResult& out, const StepMark& mark);

inline constexpr const char* kPathsOverfull =
    "ground truth: more obstacles within one robot's reach than the exact path search holds (ETA_MAX_OBSTACLES)";

/// CGO's plan for `step` from the ground truth now (obstacles sensed): one MILP per
/// communication group over the group's united knowledge (cgo_run.cpp). @return empty, else an
/// export error.
std::string cgo_plan(const Scenario& s, const Truth& tr, int step, const SimOptions& o, CgoMemory& mem, std::vector<Point2d>& plan,
                     StepRecord& rec, MethodResult& out, std::size_t& groups);
/// The CGO method over the whole run. @return empty, else the error.
std::string run_cgo(const Scenario& s, const SimOptions& o, MethodResult& out);

/// Every input of every planning call, for replay on the MCU (see benchmarks/mcu/bench_planner.cpp).
struct Recording {
  struct Obs {
    ObservationKind kind;
    int id, required;
    double x0, y0, x1, y1;
  };
  struct Call {
    std::size_t robot;
    int step;
    double x, y;
    std::vector<Obs> obs;
    std::vector<std::vector<std::uint8_t>> share, exchange;
    float out_x = 0, out_y = 0;
  };
  std::vector<Call> calls;  // step-major
  int phase = 0;            // 0: share receive, 1: exchange receive
  std::vector<std::size_t> current;  // call index per robot this step
};
/// The recording as the C++ include the M4 replay reads (recording.cpp). @return empty, else the error.
std::string write_recording(const Recording& rec, const Scenario& s, Method m, const SimOptions& o);

/// An ETA method with every robot's planner in this process (eta_run.cpp). @return empty, else the error.
std::string run_eta(const Scenario& s, Method m, const SimOptions& o, MethodResult& out);
/// The same with each robot's planner made by `make` (a RemoteRobot). @return empty, else the error.
std::string run_eta_remote(const Scenario& s, Method m, const SimOptions& o, const RemoteFactory& make, MethodResult& out);

}  // namespace eta::sim::internal
