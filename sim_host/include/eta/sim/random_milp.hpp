// Seeded random MILPs shaped like eta's local problems: bounded continuous "coordinates",
// binaries and a few small integers, sparse rows around a hidden feasible point, big-M
// disjunction rows. Header-only and heap-free, so that the host tests, the host benchmark and
// the Cortex-M4 benchmark image solve the very same instances.
#pragma once
#include <cstdint>

#include "eta/milp/model.hpp"

namespace eta::sim {

struct RandomMilpShape {
  int min_cont = 4, max_cont = 16;  ///< continuous columns in [-10, 10]
  int min_bin = 6, max_bin = 36;    ///< binary columns
  int max_int = 3;                  ///< general integers in [0, 5]
  int min_rows = 5, max_rows = 30;
  int infeasible_per_mille = 100;   ///< instances built without a hidden feasible point
};

/// splitmix64: a small deterministic PRNG (same sequence on host and target).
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

/// Fills p (cleared first) with instance `seed`. @return p.build_status() (CapacityExceeded when
/// the shape asks for more than p holds, or more than 64 columns).
template <typename T>
eta::Status random_milp(std::uint64_t seed, const RandomMilpShape& shape, eta::milp::ProblemView<T>& p) {
  using eta::milp::ColType;
  using eta::milp::Entry;
  using eta::milp::Index;
  constexpr int kMaxCols = 64;
  SplitMix64 rng{seed * 0x2545F4914F6CDD1Dull + 17};
  p.clear();
  const int nc = rng.range(shape.min_cont, shape.max_cont);
  const int nb = rng.range(shape.min_bin, shape.max_bin);
  const int ni = rng.range(0, shape.max_int);
  const int n = nc + nb + ni;
  if (n > kMaxCols) return eta::Status::CapacityExceeded;
  const bool feasible = rng.range(0, 999) >= shape.infeasible_per_mille;
  double hidden[kMaxCols];
  bool is_cont[kMaxCols];
  for (int j = 0; j < nc; ++j) {
    (void)p.add_col(T(-10), T(10), static_cast<T>(rng.range(-4, 4)), ColType::Continuous);
    hidden[j] = static_cast<double>(rng.range(-40, 40)) / 4.0;
    is_cont[j] = true;
  }
  for (int j = nc; j < nc + nb; ++j) {
    (void)p.add_col(T(0), T(1), static_cast<T>(rng.range(-9, 9)), ColType::Binary);
    hidden[j] = rng.range(0, 1);
    is_cont[j] = false;
  }
  for (int j = nc + nb; j < n; ++j) {
    (void)p.add_col(T(0), T(5), static_cast<T>(rng.range(-5, 5)), ColType::Integer);
    hidden[j] = rng.range(0, 5);
    is_cont[j] = false;
  }
  const int m = rng.range(shape.min_rows, shape.max_rows);
  const T inf = eta::milp::infinity<T>();
  for (int i = 0; i < m; ++i) {
    Entry<T> row[6];
    std::size_t len = 0;
    double act = 0;
    if (nc >= 2 && rng.range(0, 3) == 0) {
      // x_a - x_b >= d - M (1 - y): "a is d ahead of b unless y = 0".
      const int a = rng.range(0, nc - 1);
      int b = rng.range(0, nc - 1);
      if (b == a) b = (a + 1) % nc;
      const int y = nc + rng.range(0, nb - 1);
      const double d = rng.range(1, 4), bigm = 20 + d;
      row[0] = {static_cast<Index>(a), T(1)};
      row[1] = {static_cast<Index>(b), T(-1)};
      row[2] = {static_cast<Index>(y), static_cast<T>(-bigm)};
      act = hidden[a] - hidden[b] - bigm * hidden[y];
      const double rhs = d - bigm;
      const double lo = feasible && act < rhs ? act - 1 : rhs;  // keep the hidden point feasible
      (void)p.add_row(eta::Span<const Entry<T>>(row, 3), static_cast<T>(lo), inf);
      continue;
    }
    const int k = rng.range(2, 6);
    for (int e = 0; e < k; ++e) {
      const int j = rng.range(0, n - 1);
      bool dup = false;
      for (std::size_t q = 0; q < len; ++q) dup = dup || row[q].col == j;
      if (dup) continue;
      const double v = rng.range(-9, 9) + (rng.range(0, 3) == 0 ? 0.5 : 0.0);
      if (v == 0.0) continue;
      row[len++] = {static_cast<Index>(j), static_cast<T>(v)};
      act += v * hidden[j];
    }
    if (len == 0) continue;
    const int kind = rng.range(0, 5);  // 0-1 <=, 2-3 >=, 4 =, 5 ranged
    const double base = feasible ? act : rng.range(-20, 20);
    const double slack = rng.range(0, 6) / 2.0;
    T lo = -inf, hi = inf;
    bool all_int = true;
    for (std::size_t q = 0; q < len; ++q) all_int = all_int && !is_cont[row[q].col];
    if (kind <= 1) {
      hi = static_cast<T>(base + slack);
    } else if (kind <= 3) {
      lo = static_cast<T>(base - slack);
    } else if (kind == 4 && !all_int) {
      lo = hi = static_cast<T>(base);
    } else {
      lo = static_cast<T>(base - slack);
      hi = static_cast<T>(base + slack + 1);
    }
    (void)p.add_row(eta::Span<const Entry<T>>(row, len), lo, hi);
  }
  p.set_sense(rng.range(0, 1) == 0 ? eta::milp::Sense::Minimize : eta::milp::Sense::Maximize);
  return p.build_status();
}

}  // namespace eta::sim
