#include "planner_fixture.hpp"

namespace eta::test {
planner::Planner<PlannerTestConfig> g_shared_planners[kSharedPlanners];
}  // namespace eta::test
