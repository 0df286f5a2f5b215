// Seeded random MILPs shaped like eta's local problems: bounded continuous "coordinates",
// binaries and a few small integers, sparse rows around a hidden feasible point, big-M
// disjunction rows. Host-only; used by the CBC cross-check test and the solver benchmark.
#pragma once
#include <cstdint>

#include "eta/milp/model.hpp"

namespace eta::sim {

struct RandomMilpShape {
  int min_cont = 4, max_cont = 16;  ///< continuous columns in [-10, 10]
  int min_bin = 6, max_bin = 36;    ///< binary columns
  int max_int = 3;                  ///< general integers in [0, 5]
  int min_rows = 5, max_rows = 30;
  double infeasible_share = 0.1;    ///< share of instances built without a hidden feasible point
};

/// Fills p (cleared first) with instance `seed`. @return p.build_status().
template <typename T>
eta::Status random_milp(std::uint64_t seed, const RandomMilpShape& shape, eta::milp::ProblemView<T>& p);

}  // namespace eta::sim
