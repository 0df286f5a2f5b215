#include "eta/sim/random_milp.hpp"

#include <vector>

namespace eta::sim {
namespace {
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int range(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  double unit() { return static_cast<double>(next() >> 11) / 9007199254740992.0; }
};
}  // namespace

template <typename T>
eta::Status random_milp(std::uint64_t seed, const RandomMilpShape& shape, eta::milp::ProblemView<T>& p) {
  using eta::milp::ColType;
  using eta::milp::Entry;
  using eta::milp::Index;
  Rng rng{seed * 0x2545F4914F6CDD1Dull + 17};
  p.clear();
  const int nc = rng.range(shape.min_cont, shape.max_cont);
  const int nb = rng.range(shape.min_bin, shape.max_bin);
  const int ni = rng.range(0, shape.max_int);
  const bool feasible = rng.unit() >= shape.infeasible_share;
  std::vector<double> hidden;
  std::vector<bool> is_cont;
  for (int j = 0; j < nc; ++j) {
    (void)p.add_col(T(-10), T(10), static_cast<T>(rng.range(-4, 4)), ColType::Continuous);
    hidden.push_back(static_cast<double>(rng.range(-40, 40)) / 4.0);
    is_cont.push_back(true);
  }
  for (int j = 0; j < nb; ++j) {
    (void)p.add_col(T(0), T(1), static_cast<T>(rng.range(-9, 9)), ColType::Binary);
    hidden.push_back(rng.range(0, 1));
    is_cont.push_back(false);
  }
  for (int j = 0; j < ni; ++j) {
    (void)p.add_col(T(0), T(5), static_cast<T>(rng.range(-5, 5)), ColType::Integer);
    hidden.push_back(rng.range(0, 5));
    is_cont.push_back(false);
  }
  const int n = nc + nb + ni;
  const int m = rng.range(shape.min_rows, shape.max_rows);
  const T inf = eta::milp::infinity<T>();
  for (int i = 0; i < m; ++i) {
    std::vector<Entry<T>> row;
    double act = 0;
    const bool big_m = nc >= 2 && rng.range(0, 3) == 0;
    if (big_m) {
      // x_a - x_b >= d - M (1 - y): a disjunction "a is d ahead of b unless y = 0".
      const int a = rng.range(0, nc - 1);
      int b = rng.range(0, nc - 1);
      if (b == a) b = (a + 1) % nc;
      const int y = nc + rng.range(0, nb - 1);
      const double d = rng.range(1, 4), bigm = 20 + d;
      row = {{static_cast<Index>(a), T(1)}, {static_cast<Index>(b), T(-1)}, {static_cast<Index>(y), static_cast<T>(-bigm)}};
      act = hidden[static_cast<std::size_t>(a)] - hidden[static_cast<std::size_t>(b)] - bigm * hidden[static_cast<std::size_t>(y)];
      const double rhs = d - bigm;
      if (feasible && act < rhs) {  // keep the hidden point feasible: relax the distance
        (void)p.add_row(eta::Span<const Entry<T>>(row.data(), row.size()), static_cast<T>(act - 1), inf);
      } else {
        (void)p.add_row(eta::Span<const Entry<T>>(row.data(), row.size()), static_cast<T>(rhs), inf);
      }
      continue;
    }
    const int k = rng.range(2, 6);
    for (int e = 0; e < k; ++e) {
      const auto j = static_cast<Index>(rng.range(0, n - 1));
      bool dup = false;
      for (const auto& q : row) dup = dup || q.col == j;
      if (dup) continue;
      const double v = rng.range(-9, 9) + (rng.range(0, 3) == 0 ? 0.5 : 0.0);
      if (v == 0.0) continue;
      row.push_back({j, static_cast<T>(v)});
      act += v * hidden[j];
    }
    if (row.empty()) continue;
    const int kind = rng.range(0, 5);  // 0-1 <=, 2-3 >=, 4 =, 5 ranged
    const double base = feasible ? act : rng.range(-20, 20);
    const double slack = rng.range(0, 6) / 2.0;
    T lo = -inf, hi = inf;
    bool all_int = true;
    for (const auto& q : row) all_int = all_int && !is_cont[q.col];
    if (kind <= 1) hi = static_cast<T>(base + slack);
    else if (kind <= 3) lo = static_cast<T>(base - slack);
    else if (kind == 4 && !all_int) lo = hi = static_cast<T>(base);
    else {
      lo = static_cast<T>(base - slack);
      hi = static_cast<T>(base + slack + 1);
    }
    (void)p.add_row(eta::Span<const Entry<T>>(row.data(), row.size()), lo, hi);
  }
  p.set_sense(rng.range(0, 1) == 0 ? eta::milp::Sense::Minimize : eta::milp::Sense::Maximize);
  return p.build_status();
}

template eta::Status random_milp(std::uint64_t, const RandomMilpShape&, eta::milp::ProblemView<float>&);
template eta::Status random_milp(std::uint64_t, const RandomMilpShape&, eta::milp::ProblemView<double>&);

}  // namespace eta::sim
