// eta_mcu_bench_planner: the planner on the emulated MCU (M4, M7, RV32), replaying every planning
// call of the paper's scenario as the host simulator recorded it (ETA_REPLAY_CALLS, paper_calls.inc by default:
// each robot's state, sensing and received frames per period, and the position the host chose).
// Counts instructions per planning call under -icount shift=0 (instruction_clock.hpp),
// and checks that every output is bit-identical to the host's: exit code 1 on a mismatch.
// Built for the host too (eta_bench_planner_replay: nanoseconds instead of instructions), so
// the same calls can be profiled there and the recording checked against the host planner.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "eta/planner/planner.hpp"
#include "instruction_clock.hpp"

namespace {

struct RecRobot {
  unsigned id;
  float speed, sensing, comm;
};
struct RecCall {
  unsigned robot;
  int step;
  float x, y;
  unsigned obs0, nobs, share0, nshare, exch0, nexch;
  float out_x, out_y;
};
/// sim_host's ObservationKind, as the recording writes it.
enum RecKind : int { kRecTarget = 1, kRecObstacle = 2, kRecExplored = 3 };
struct RecObs {
  int kind, id, required;  ///< kind: a RecKind
  float x0, y0, x1, y1;
};
struct RecFrame {
  unsigned offset, len;
};
#ifndef ETA_REPLAY_CALLS  // the recording (benchmarks/mcu/CMakeLists.txt: one replay per recording)
#define ETA_REPLAY_CALLS "paper_calls.inc"
#endif
#include ETA_REPLAY_CALLS

constexpr std::size_t kCallCount = sizeof kCalls / sizeof kCalls[0];
/// A port that serves recorded frames and swallows what the planner sends.
struct ReplayPort {
  unsigned next = 0, end = 0;
  std::uint32_t sent = 0, bytes = 0;
};
ReplayPort g_port;
std::int32_t replay_send(void* ctx, std::uint16_t, const std::uint8_t*, std::size_t len) {
  auto* p = static_cast<ReplayPort*>(ctx);
  ++p->sent;
  p->bytes += static_cast<std::uint32_t>(len);
  return static_cast<std::int32_t>(len);
}
std::int32_t replay_recv(void* ctx, std::uint8_t* buf, std::size_t cap, eta::port::RxMeta* meta) {
  auto* p = static_cast<ReplayPort*>(ctx);
  if (p->next >= p->end) return 0;
  const RecFrame& f = kFrames[p->next++];
  if (f.len > cap) return eta::port::error_code(eta::Status::NoBufs);
  std::memcpy(buf, kBytes + f.offset, f.len);
  if (meta != nullptr) *meta = eta::port::RxMeta{0, 0, 0};
  return static_cast<std::int32_t>(f.len);
}
std::uint64_t replay_now(void*) { return 0; }
eta::port::RadioCaps replay_caps(void*) { return eta::port::RadioCaps{0, 1}; }
constexpr eta::port::RadioOps kReplayOps{nullptr, &replay_send, &replay_recv, &replay_now, &replay_caps};

// The recording's capacity rung (sim::Capacity; NewGroundConfig for a new-ground recording), with
// the explored grid the recording names (ExploredView::Reach and new ground need one).
constexpr bool kNewGround = kExploration == static_cast<int>(eta::planner::Exploration::NewGround);
using Rung = std::conditional_t<kNewGround, eta::planner::NewGroundConfig,
                                std::conditional_t<kCapacity == 1, eta::planner::MediumConfig,
                                                   std::conditional_t<kCapacity == 2, eta::planner::SmallConfig,
                                                                      eta::planner::DefaultConfig>>>;
constexpr const char* kRungName = kNewGround      ? "NewGroundConfig"
                                  : kCapacity == 1 ? "MediumConfig"
                                  : kCapacity == 2 ? "SmallConfig"
                                                   : "DefaultConfig";
using BenchConfig = eta::planner::Config<Rung::kRows, Rung::kCols, Rung::kNnz, Rung::kNodes, kGrid, Rung::kNeighbours,
                                         Rung::kLocalTargets, Rung::kLocalExplored>;
eta::planner::Planner<BenchConfig> g_planner;
std::uint64_t g_plan[kCallCount];
std::uint64_t g_period[kCallCount];

using eta::bench::instructions;
using eta::bench::ticks;
std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
std::uint64_t percentile(std::uint64_t* v, std::size_t n, std::size_t pct) {
  std::sort(v, v + n);
  return v[std::min(n - 1, n * pct / 100)];
}

/// What one replay of every recorded call measured.
struct ReplayResult {
  unsigned mismatches = 0;         ///< outputs that differ from the host's recording
  unsigned out_of_reach = 0;       ///< outputs farther than speed x tau (L1) or outside the box
  std::uint32_t max_pivots = 0;    ///< PlanInfo::period_pivots, largest over the calls
  std::uint32_t max_scorings = 0;  ///< PlanInfo::period_scorings, largest over the calls
};

/// Replays every recorded call with `settings`, printing one line per call when `print`.
/// @return false when a phase refused its input.
bool replay(const eta::planner::PlannerSettings& settings, bool print, ReplayResult* out) {
  using T = eta::Scalar;
  const eta::model::Rect<T> box{{kBox[0], kBox[1]}, {kBox[2], kBox[3]}};
  unsigned current = ~0u;
  g_port = ReplayPort{};
  for (std::size_t c = 0; c < kCallCount; ++c) {
    const RecCall& call = kCalls[c];
    const RecRobot& r = kRobots[call.robot];
    if (call.robot != current) {
      current = call.robot;
      if (g_planner.init(eta::port::Radio{&kReplayOps, &g_port}, settings) != eta::Status::Ok) return false;
    }
    const std::uint64_t t0 = ticks();
    const eta::model::Robot<T> self{static_cast<std::uint16_t>(r.id), {call.x, call.y}, r.speed, r.sensing, r.comm};
    if (g_planner.begin_period(static_cast<std::uint16_t>(call.step), self, box, kTau) != eta::Status::Ok) return false;
    for (unsigned k = call.obs0; k < call.obs0 + call.nobs; ++k) {
      const RecObs& o = kObs[k];
      if (o.kind == kRecTarget) {
        (void)g_planner.observe_target(eta::model::Target<T>{static_cast<std::uint8_t>(o.id), {o.x0, o.y0},
                                                             static_cast<std::uint8_t>(o.required)});
      } else if (o.kind == kRecObstacle) {
        (void)g_planner.observe_obstacle(eta::model::Rect<T>{{o.x0, o.y0}, {o.x1, o.y1}});
      } else {
        (void)g_planner.observe_explored(eta::model::Rect<T>{{o.x0, o.y0}, {o.x1, o.y1}});
      }
    }
    (void)g_planner.share();
    g_port.next = call.share0;
    g_port.end = call.share0 + call.nshare;
    (void)g_planner.receive();
    const std::uint64_t t1 = ticks();
    (void)g_planner.plan();
    (void)g_planner.exchange();
    g_port.next = call.exch0;
    g_port.end = call.exch0 + call.nexch;
    (void)g_planner.receive();
    (void)g_planner.update();
    const std::uint64_t t2 = ticks();
    g_plan[c] = instructions(t2 - t1);
    g_period[c] = instructions(t2 - t0);
    const auto p = g_planner.next_position();
    const bool match = bits(p.x) == bits(call.out_x) && bits(p.y) == bits(call.out_y);
    const T l1 = (p.x > call.x ? p.x - call.x : call.x - p.x) + (p.y > call.y ? p.y - call.y : call.y - p.y);
    const bool in_reach = box.contains(p) && l1 <= r.speed * kTau * T(1.0001);
    out->mismatches += match ? 0 : 1;
    out->out_of_reach += in_reach ? 0 : 1;
    out->max_pivots = std::max(out->max_pivots, g_planner.info().period_pivots);
    out->max_scorings = std::max(out->max_scorings, g_planner.info().period_scorings);
    if (print) {
      std::printf("%u %d %lu %lu %s\n", r.id, call.step, static_cast<unsigned long>(g_plan[c]),
                  static_cast<unsigned long>(g_period[c]), match ? "yes" : "NO");
    }
  }
  return true;
}

/// Two budgets for the budgeted replays [pivots, scorings per period].
constexpr std::uint32_t kBudgets[2][2] = {{1500, 3000}, {500, 1000}};

}  // namespace

ETA_INSTRUCTION_CLOCK_ISR

int main() {
  eta::bench::clock_start();
  eta::planner::PlannerSettings settings;
  settings.mode = static_cast<eta::planner::Mode>(kMode);
  settings.rounds = static_cast<std::uint8_t>(kRounds);
  settings.tuning.solver.max_nodes = kNodes;
  settings.tuning.solver.heuristic_period = kHeuristicPeriod;
  settings.tuning.search_evaluations = kSearchEvaluations;
  settings.tuning.search_stall = kSearchStall;
  settings.explored_view = static_cast<eta::planner::ExploredView>(kExploredView);
  settings.explored_margin_percent = static_cast<std::uint8_t>(kExploredMargin);
  settings.local_explorers = static_cast<std::uint8_t>(kLocalExplorers);
  settings.tuning.search_restarts = static_cast<std::uint8_t>(kSearchRestarts);
  settings.tuning.search_restart_calls = static_cast<std::uint8_t>(kSearchRestartCalls);
  settings.tuning.solver.improve_incumbent = kImproveIncumbent;
  settings.neighbours = static_cast<std::uint8_t>(kNeighbours);
  settings.local_targets = static_cast<std::uint8_t>(kLocalTargets);
  settings.local_explored = static_cast<std::uint8_t>(kLocalExplored);
  settings.exploration = static_cast<eta::planner::Exploration>(kExploration);
  settings.claims = static_cast<eta::planner::Claims>(kClaims);
  settings.occupancy = static_cast<eta::planner::Occupancy>(kOccupancy);
  std::printf("robot step instructions_plan_update instructions_period match\n");
  ReplayResult full;
  if (!replay(settings, true, &full)) return 2;
  const unsigned mismatches = full.mismatches;
  const std::size_t n = kCallCount;
  const std::uint32_t sent = g_port.sent, bytes = g_port.bytes;
  const std::uint64_t pmax = *std::max_element(g_plan, g_plan + n), qmax = *std::max_element(g_period, g_period + n);
  const std::uint64_t pmed = percentile(g_plan, n, 50), p90 = percentile(g_plan, n, 90);
  const std::uint64_t qmed = percentile(g_period, n, 50);
  std::printf("planning calls %lu, outputs bit-identical to the host: %lu, mismatches %u\n", static_cast<unsigned long>(n),
              static_cast<unsigned long>(n - mismatches), mismatches);
  std::printf("%s per planning call (plan + exchange + update): median %lu p90 %lu max %lu\n", eta::bench::kClockUnit,
              static_cast<unsigned long>(pmed), static_cast<unsigned long>(p90), static_cast<unsigned long>(pmax));
  std::printf("%s per period (all phases): median %lu max %lu\n", eta::bench::kClockUnit, static_cast<unsigned long>(qmed),
              static_cast<unsigned long>(qmax));
  std::printf("frames sent per robot period %lu.%02lu, bytes %lu\n", static_cast<unsigned long>(sent / n),
              static_cast<unsigned long>((sent % n) * 100 / n), static_cast<unsigned long>(bytes / n));
  std::printf("sizeof(Planner<%s>) %lu bytes\n", kRungName, static_cast<unsigned long>(sizeof g_planner));
  std::printf("budget unbounded: pivots per period max %lu, scorings per period max %lu\n",
              static_cast<unsigned long>(full.max_pivots), static_cast<unsigned long>(full.max_scorings));
  // The same calls under two PlanningBudgets: outputs differ from the recording (not compared);
  // every period's work stays within the budget and every answer within reach.
  unsigned budget_failures = 0;
  for (const auto& budget : kBudgets) {
    eta::planner::PlannerSettings b = settings;
    b.budget.pivots = budget[0];
    b.budget.scorings = budget[1];
    ReplayResult r;
    if (!replay(b, false, &r)) return 2;
    const bool within = r.max_pivots <= budget[0] && r.max_scorings <= budget[1] && r.out_of_reach == 0;
    budget_failures += within ? 0 : 1;
    std::printf("budget pivots %lu scorings %lu: %s per planning call median %lu max %lu; pivots max %lu, "
                "scorings max %lu, answers out of reach %u, same as unbounded %lu of %lu\n",
                static_cast<unsigned long>(budget[0]), static_cast<unsigned long>(budget[1]), eta::bench::kClockUnit,
                static_cast<unsigned long>(percentile(g_plan, n, 50)),
                static_cast<unsigned long>(*std::max_element(g_plan, g_plan + n)),
                static_cast<unsigned long>(r.max_pivots), static_cast<unsigned long>(r.max_scorings), r.out_of_reach,
                static_cast<unsigned long>(n - r.mismatches), static_cast<unsigned long>(n));
  }
  return mismatches == 0 && budget_failures == 0 ? 0 : 1;
}
