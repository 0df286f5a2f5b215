// Shared helpers for MILP tests: statically allocated problem/workspace per scalar type and a
// deterministic PRNG (splitmix64), so host and Cortex-M4 runs see the same instances.
#pragma once
#include <cstdint>

#include "eta/milp/solver.hpp"

namespace eta::test {

template <typename T>
struct MilpFixture {
  static constexpr std::size_t kRows = 40, kCols = 64, kNnz = 640, kNodes = 4096;
  using ProblemT = eta::milp::Problem<T, kRows, kCols, kNnz>;
  using WorkspaceT = eta::milp::Workspace<T, kRows, kCols, kNodes>;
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

struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform integer in [lo, hi].
  int range(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
};

}  // namespace eta::test
