// The simulator's entry points: run_method (every robot's planner in this process, or CGO) and
// run_method_remote (each robot's planner elsewhere), and the trace hash.
#include "eta/sim/simulator.hpp"

#include <algorithm>

#include "eta/detail/hash.hpp"
#include "sim_internal.hpp"

namespace eta::sim {
namespace {

std::string check_capacity(const Scenario& s) {
  // More targets, obstacles or robots than a planner's stores or one MILP holds are the world's
  // business: the planners' stores and CGO's group worlds keep the nearest (and count the rest).
  if (s.targets.size() > 256) return "more than 256 targets (target ids are 0..255)";
  if (s.obstacles.size() > 4096) return "more than 4096 obstacles";
  if (s.k > static_cast<int>(kMaxNeighbours)) return "k larger than the compile-time ETA_MAX_NEIGHBOURS";
  for (const auto& t : s.targets) {
    if (t.path.empty()) return "a target without waypoints";
  }
  return "";
}

}  // namespace

namespace internal {

StepMark begin_guarded_step(const SimOptions& o, int step, const MethodResult& out) {
  const StepMark m{assert_count(), out.plan_us.size(), out.solves.size(), out.warnings.size()};
  if (step == o.inject_assert_step) assert_failed(ErrorCode::IndexOutOfRange, __FILE__, __LINE__);
  return m;
}

bool stop_after_step(MethodResult& out, const StepMark& mark) {
  const StopReason r = stop_requested();
  if (r == StopReason::None) return false;
  if (assert_count() != mark.asserts && !out.steps.empty()) {
    out.steps.pop_back();
    out.plan_us.resize(mark.plan_calls);
    out.solves.resize(mark.solves);
    out.warnings.resize(mark.warnings);
  }
  out.partial = true;
  out.stop_reason = r == StopReason::Assert ? "assert: " + first_assert() : to_string(r);
  return true;
}

}  // namespace internal

std::uint64_t trace_hash(const MethodResult& r, std::uint64_t medium_hash) {
  detail::Fnv1a64 h;
  for (const auto& st : r.steps) {
    for (const auto& p : st.after) {
      h.bytes(&p.x, sizeof p.x);
      h.bytes(&p.y, sizeof p.y);
    }
    h.bytes(&st.covered, sizeof st.covered);
  }
  h.bytes(&medium_hash, sizeof medium_hash);
  return h.value;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string run_method(const Scenario& s, Method m, const SimOptions& o, MethodResult& out) {
  out = MethodResult{};
  out.method = m;
  const std::string cap = check_capacity(s);
  if (!cap.empty()) return cap;
  if (o.steps < 1 || o.rounds < 1 || o.rounds > 255) return "steps and rounds must be >= 1 (rounds <= 255)";
  if (m == Method::Cgo) return internal::run_cgo(s, o, out);
  return internal::run_eta(s, m, o, out);
}

std::string run_method_remote(const Scenario& s, Method m, const SimOptions& o, const RemoteFactory& make,
                              MethodResult& out) {
  out = MethodResult{};
  out.method = m;
  const std::string cap = check_capacity(s);
  if (!cap.empty()) return cap;
  if (m == Method::Cgo) return "CGO is centralized: it has no robot planners to run remotely";
  if (o.steps < 1 || o.rounds < 1 || o.rounds > 255) return "steps and rounds must be >= 1 (rounds <= 255)";
  if (!o.export_dir.empty() || !o.record_file.empty()) return "--export-milp and --record need the planners in this process";
  return internal::run_eta_remote(s, m, o, make, out);
}

}  // namespace eta::sim
