// Shared helpers for MILP tests: statically allocated problem/workspace per scalar type, and
// the project's deterministic PRNG, so host and Cortex-M4 runs see the same instances.
#pragma once
#include <cstdint>

#include "eta/milp/solver.hpp"
#include "eta/sim/random_milp.hpp"

namespace eta::test {

template <typename T>
struct MilpFixture {
  static constexpr std::size_t kRows = 40, kCols = 64, kNnz = 640, kNodes = 4096;
  using ProblemT = eta::milp::Problem<T, kRows, kCols, kNnz>;
  using WorkspaceT = eta::milp::Workspace<T, kRows, kCols, kNnz, kNodes>;
  static ProblemT& problem() {
    static ProblemT p;
    return p;
  }
  static WorkspaceT& workspace() {
    static WorkspaceT w;
    return w;
  }
  static eta::milp::ProblemView<T> fresh() {
    auto v = problem().view();
    v.clear();
    return v;
  }
  static eta::milp::Result<T> solve(const eta::milp::Settings<T>& s = eta::milp::Settings<T>{}) {
    return eta::milp::solve(problem().view(), workspace().view(), s);
  }
};

using eta::sim::SplitMix64;

}  // namespace eta::test
