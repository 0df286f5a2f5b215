// The large-capacity instantiation used by host tools and tests on public instances
// (Netlib / MIPLIB 3 sizes). Static storage only: these are megabytes.
#pragma once
#include "eta/milp/solver.hpp"

namespace eta::sim {
inline constexpr std::size_t kHostRows = 512, kHostCols = 1024, kHostNnz = 16384, kHostNodes = 1u << 18;
using HostProblem = eta::milp::Problem<double, kHostRows, kHostCols, kHostNnz>;
using HostWorkspace = eta::milp::Workspace<double, kHostRows, kHostCols, kHostNnz, kHostNodes>;
}  // namespace eta::sim
