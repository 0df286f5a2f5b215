// A small scenario for simulator tests: three robots, two targets (one needs two robots), one
// obstacle; a run of every method takes well under a second.
#pragma once

namespace eta::test {
inline constexpr const char* kSmallScenario = R"(eta-scenario 1
# three robots, two targets (one needs two robots), one obstacle
box 0 0 8 8
tau 2
k 4
weights auto
obstacle 3 3 5 5
explored 0 0 1 1
robot 0 1 1 1 1 3
robot 1 2 1 1 1 3
robot 2 1 2 1 1.2 3
target 1 1 0.2 1 - 2 2 4 2
target 2 2 0.1 1 - 1.5 1.5 1.5 3
)";
}  // namespace eta::test
