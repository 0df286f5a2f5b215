// The node heuristics: simple rounding, dives (Settings::dive_period) and incumbent
// improvement (Settings::improve_incumbent). Their LPs are not B&B nodes; their pivots share
// Settings::heuristic_pivot_percent of the tree's.
#include "search.hpp"

namespace eta::milp::detail {

/// Locks of column j: rows that rounding it down (up) could violate.
template <typename T>
void BranchAndBound<T>::count_locks(Index j, std::uint32_t* down, std::uint32_t* up) const noexcept {
  *down = *up = 0;
  for (std::uint32_t e = w_.col_start[j]; e < w_.col_start[j + 1]; ++e) {
    const Index i = w_.col_row[e];
    const T a = p_.entry_value(w_.col_entry[e]);
    const bool lo = finite(p_.row_lo(i)), hi = finite(p_.row_hi(i));
    if (a > T(0)) {
      *down += lo ? 1u : 0u;
      *up += hi ? 1u : 0u;
    } else if (a < T(0)) {
      *down += hi ? 1u : 0u;
      *up += lo ? 1u : 0u;
    }
  }
}

/// Rounds every fractional integer column of the LP point in a direction no row locks (by cost
/// when both are free). @return an incumbent was found.
template <typename T>
bool BranchAndBound<T>::try_simple_rounding() noexcept {
  for (Index j = 0; j < n_; ++j) {
    const T v = w_.x[j];
    w_.trial[j] = v;
    if (!p_.is_integer(j)) continue;
    const T f = v - floor_of(v);
    if (f <= s_.int_tol || f >= T(1) - s_.int_tol) {
      w_.trial[j] = floor_of(v + T(0.5));
      continue;
    }
    std::uint32_t down = 0, up = 0;
    count_locks(j, &down, &up);
    if (down == 0 && (up != 0 || w_.c[j] >= T(0))) {
      w_.trial[j] = floor_of(v);
    } else if (up == 0) {
      w_.trial[j] = floor_of(v) + T(1);
    } else {
      return false;
    }
  }
  const bool had = has_incumbent_;
  const T before = incumbent_z_;
  if (!try_incumbent(w_.trial)) return false;
  return !had || incumbent_z_ < before;
}

/// The column a dive fixes next and its direction; kNoIndex when the LP point is integral.
/// all_roundable: every fractional column can be rounded one way without violating a row.
template <typename T>
Index BranchAndBound<T>::choose_dive(DiveRule rule, bool* up_out, bool* all_roundable) const noexcept {
  Index best = kNoIndex;
  T best_score = infinity<T>();
  *all_roundable = true;
  for (Index j = 0; j < n_; ++j) {
    if (!p_.is_integer(j)) continue;
    const T v = w_.x[j];
    const T f = v - floor_of(v);
    if (f <= s_.int_tol || f >= T(1) - s_.int_tol) continue;
    std::uint32_t down = 0, up = 0;
    count_locks(j, &down, &up);
    const bool roundable = down == 0 || up == 0;
    *all_roundable = *all_roundable && roundable;
    bool dir_up;
    T score;
    switch (rule) {
      case DiveRule::Guided: {
        dir_up = w_.incumbent[j] > v;
        score = dir_up ? T(1) - f : f;
        break;
      }
      case DiveRule::Fractional: {
        dir_up = f >= T(0.5);
        score = dir_up ? T(1) - f : f;
        break;
      }
      case DiveRule::Coefficient:
      default: {
        dir_up = up < down || (up == down && f >= T(0.5));
        const T dist = dir_up ? T(1) - f : f;
        score = static_cast<T>(dir_up ? up : down) + dist;  // fewest locks, then nearest
        break;
      }
    }
    // Columns that round without harm come last: simple rounding settles them.
    if (roundable) score += T(1e6);
    if (score < best_score) {
      best_score = score;
      best = j;
      *up_out = dir_up;
    }
  }
  return best;
}

/// Dives from the LP optimum of the current node (its bounds in w_.lb/ub); leaves the LP and
/// the working bounds changed (the next node re-applies its own).
template <typename T>
void BranchAndBound<T>::dive(DiveRule rule) noexcept {
  ++res_.dives;
  const std::uint32_t found_before = res_.incumbent_updates;
  for (Index depth = 0; depth < n_ && heuristic_budget_left(); ++depth) {
    bool up = false, all_roundable = false;
    const Index j = choose_dive(rule, &up, &all_roundable);
    if (j == kNoIndex) {
      (void)try_incumbent(w_.x);
      break;
    }
    if (all_roundable && try_simple_rounding()) break;
    const T v = w_.x[j];
    const T old_lb = w_.lb[j], old_ub = w_.ub[j];
    bool ok = false;
    // With node propagation the fixing is propagated too (which the backtrack could not undo:
    // then no backtrack).
    const int attempts = s_.node_propagation ? 1 : 2;
    for (int attempt = 0; attempt < attempts && !ok; ++attempt) {
      w_.lb[j] = old_lb;
      w_.ub[j] = old_ub;
      if (up) {
        w_.lb[j] = floor_of(v) + T(1);
      } else {
        w_.ub[j] = floor_of(v);
      }
      const LpStatus st = s_.node_propagation && !call_propagate_node() ? LpStatus::Infeasible : heuristic_lp();
      ++res_.dive_lps;
      if (st == LpStatus::Optimal && !prunable(lp_.objective())) {
        ok = true;
      } else if (st != LpStatus::Infeasible && st != LpStatus::Cutoff && st != LpStatus::Optimal) {
        break;  // iteration limit or numerical trouble: the tree handles it
      }
      up = !up;  // one backtrack: the other side of the same column
    }
    if (!ok) break;
  }
  res_.dive_incumbents += res_.incumbent_updates - found_before;
}

/// Incumbent improvement (Settings::improve_incumbent); leaves the LP and the working bounds
/// changed, like a dive.
template <typename T>
void BranchAndBound<T>::improve() noexcept {
  improved_at_ = res_.incumbent_updates;
  for (Index j = 0; j < n_ && has_incumbent_ && heuristic_budget_left(); ++j) {
    if (!p_.is_integer(j) || w_.c[j] == T(0)) continue;
    const T v = w_.incumbent[j] + (w_.c[j] < T(0) ? T(1) : T(-1));  // minimising: cheaper side
    if (v < w_.root_lb[j] || v > w_.root_ub[j]) continue;
    for (Index k = 0; k < n_; ++k) {
      const bool fix = p_.is_integer(k);
      w_.lb[k] = fix ? w_.incumbent[k] : w_.root_lb[k];
      w_.ub[k] = fix ? w_.incumbent[k] : w_.root_ub[k];
    }
    w_.lb[j] = w_.ub[j] = v;
    for (std::uint32_t e = w_.col_start[j]; e < w_.col_start[j + 1]; ++e) {
      const Index i = w_.col_row[e];
      for (std::uint32_t q = p_.row_begin(i); q < p_.row_end(i); ++q) {
        const Index k = p_.entry_col(q);
        if (k == j) continue;
        w_.lb[k] = w_.root_lb[k];
        w_.ub[k] = w_.root_ub[k];
      }
    }
    const std::uint32_t found = res_.incumbent_updates;
    const LpStatus st = heuristic_lp();
    ++res_.improvement_lps;
    if (st == LpStatus::Optimal && !prunable(lp_.objective())) dive(DiveRule::Coefficient);
    if (st == LpStatus::IterationLimit || st == LpStatus::Numerical || st == LpStatus::NeedPrimal) break;
    if (res_.incumbent_updates != found) ++res_.improvements;
  }
}

template void BranchAndBound<float>::count_locks(Index, std::uint32_t*, std::uint32_t*) const noexcept;
template bool BranchAndBound<float>::try_simple_rounding() noexcept;
template Index BranchAndBound<float>::choose_dive(DiveRule, bool*, bool*) const noexcept;
template void BranchAndBound<float>::dive(DiveRule) noexcept;
template void BranchAndBound<float>::improve() noexcept;
template void BranchAndBound<double>::count_locks(Index, std::uint32_t*, std::uint32_t*) const noexcept;
template bool BranchAndBound<double>::try_simple_rounding() noexcept;
template Index BranchAndBound<double>::choose_dive(DiveRule, bool*, bool*) const noexcept;
template void BranchAndBound<double>::dive(DiveRule) noexcept;
template void BranchAndBound<double>::improve() noexcept;

}  // namespace eta::milp::detail
