// Reliability branching (opt-in, Settings::reliability): columns whose pseudocosts have too few
// observations are scored by trial LPs of both children (dual simplex, warm-started, capped).
#include "search.hpp"

namespace eta::milp::detail {

template <typename T>
void BranchAndBound<T>::strong_branch(T z, Branch<T>* best) noexcept {
  Candidate<T> cand[kMaxStrongCandidates];
  std::uint32_t ncand = 0;
  Branch<T> unused;
  (void)scan_branching(z, &unused, cand, &ncand);
  const std::uint32_t tree_nodes = res_.nodes > 0 ? res_.nodes : 1u;
  const std::uint32_t mean_pivots = (res_.iterations - heuristic_pivots_ - pump_pivots_ - strong_pivots_) / tree_nodes;
  const std::uint32_t cap = s_.strong_pivots != 0 ? s_.strong_pivots : max_of(std::uint32_t{10}, 2u * mean_pivots);
  std::uint32_t since_best = 0;
  for (std::uint32_t k = 0; k < ncand; ++k) {
    const Index j = cand[k].var;
    const T v = cand[k].value;
    const T f = v - floor_of(v);
    T bound[2] = {z, z};
    bool open[2] = {true, true};
    for (std::uint32_t dir = 0; dir < 2; ++dir) {
      const T old_lb = w_.lb[j], old_ub = w_.ub[j];
      if (dir == 0) {
        w_.ub[j] = floor_of(v);
      } else {
        w_.lb[j] = floor_of(v) + T(1);
      }
      lp_.sync_nonbasic();
      const std::uint32_t before = res_.iterations;
      const LpStatus st = lp_.solve_dual(cutoff(), cap);
      strong_pivots_ += res_.iterations - before;
      ++res_.strong_lps;
      if (st == LpStatus::Optimal || st == LpStatus::PivotCap) {
        bound[dir] = max_of(lp_.objective(), z);
        if (st == LpStatus::Optimal && !prunable(bound[dir]) && lp_point_integral()) (void)try_incumbent(w_.x);
        open[dir] = !prunable(bound[dir]);
      } else if (st == LpStatus::Infeasible || st == LpStatus::Cutoff) {
        open[dir] = false;
      }
      w_.lb[j] = old_lb;
      w_.ub[j] = old_ub;
      if (st != LpStatus::Optimal && st != LpStatus::PivotCap && st != LpStatus::Infeasible &&
          st != LpStatus::Cutoff) {
        return;  // iteration limit or numerical trouble: the pseudocosts decide
      }
    }
    // The trials are pseudocost observations (a capped one: a lower bound of the gain).
    for (std::uint32_t dir = 0; dir < 2; ++dir) {
      if (!open[dir]) continue;
      const std::uint32_t slot = 2u * j + dir;
      const T dist = dir == 0 ? f : T(1) - f;
      if (w_.pc_count[slot] < 0xFF) {
        w_.pc_sum[slot] += (bound[dir] - z) / dist;
        ++w_.pc_count[slot];
      }
    }
    Branch<T> measured;
    measured.var = j;
    measured.value = v;
    measured.measured = true;
    for (std::uint32_t dir = 0; dir < 2; ++dir) {
      measured.bound[dir] = bound[dir];
      measured.open[dir] = open[dir];
    }
    if (!open[0] || !open[1]) {
      // A closed side: branch here at once (one child, or none when both closed).
      res_.strong_closed += (open[0] ? 0u : 1u) + (open[1] ? 0u : 1u);
      *best = measured;
      return;
    }
    measured.score = max_of(bound[0] - z, T(kMinGain)) * max_of(bound[1] - z, T(kMinGain));
    if (measured.score > best->score) {
      *best = measured;
      since_best = 0;
    } else if (++since_best >= s_.strong_lookahead) {
      return;
    }
  }
}

template void BranchAndBound<float>::strong_branch(float, Branch<float>*) noexcept;
template void BranchAndBound<double>::strong_branch(double, Branch<double>*) noexcept;

}  // namespace eta::milp::detail
