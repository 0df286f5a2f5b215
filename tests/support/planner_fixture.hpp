// The planners the planner suites share: one set in the test binary, since the MCU test images'
// RAM is tight (a planner of this configuration is 80 KB in float, 129 KB in double). Every
// test case init()s the ones it uses.
#pragma once
#include "eta/planner/planner.hpp"

namespace eta::test {

/// Large enough for the hand-made situations of the planner suites (2-4 robots, a few
/// targets), with a 64 x 64 explored grid; larger local problems shrink to fit (counted).
using PlannerTestConfig = planner::Config<160, 192, 2048, 400, 64>;
inline constexpr std::size_t kSharedPlanners = 3;
extern planner::Planner<PlannerTestConfig> g_shared_planners[kSharedPlanners];

}  // namespace eta::test
