// The feasibility pump (opt-in, Settings::pump_rounds): at the root, while there is no
// incumbent, LPs that minimise the L1 distance of the integer columns at a bound to the
// rounding of the previous LP point, blended with the objective; cycles broken by flips and
// deterministic noise. Linked through extended_search<T>() only.
#include "search.hpp"

#include "eta/detail/hash.hpp"

namespace eta::milp::detail {

/// One run of the pump over the search's root LP. The current rounding lives in the
/// incumbent's storage (free while there is none; an incumbent found overwrites it and the
/// pump stops).
template <typename T>
class FeasibilityPump {
 public:
  explicit FeasibilityPump(BranchAndBound<T>& bb) noexcept : b_(bb), rounded_(bb.w_.incumbent) {}

  void run() noexcept;

 private:
  static constexpr std::uint32_t kFlips = 10;   ///< columns flipped when a rounding repeats
  static constexpr std::uint32_t kHistory = 8;  ///< roundings remembered for cycle detection

  /// The objective's weight in the blend: sqrt(integers) / ||c|| scales it to the distance's.
  void start() noexcept;
  /// Internal costs: the true ones (to judge a point).
  void set_true_costs() noexcept;
  /// Internal costs: the pump's blend (distance of the integer columns at a bound to the
  /// rounding, plus the scaled objective with this weight).
  void set_pump_costs(T weight) noexcept;
  /// Column j's rounding moved by one away from the rounding, towards v, within its bounds.
  void flip(Index j, T v) noexcept;
  /// The LP point, rounded, as an incumbent (judged with the true costs). @return found.
  bool try_point() noexcept;
  /// The LP point's rounding into rounded_, and the columns farthest from it into far_.
  /// @return the rounding is the previous one.
  bool round_lp_point() noexcept;
  /// The rounding with the continuous columns re-solved (an LP point rounded rarely satisfies
  /// big-M rows exactly): integer columns fixed, the dual simplex from the pump's basis.
  LpStatus solve_with_rounding_fixed() noexcept;
  /// A rounding seen in the last rounds is a cycle: the last one repeated (same), flip the
  /// columns farthest from it; an older one, perturb every integer column.
  void break_cycle(std::uint32_t round, bool same) noexcept;
  /// One pump LP (the primal simplex, or the dual from the current basis), counted as the pump's.
  LpStatus pump_lp(bool primal) noexcept;

  BranchAndBound<T>& b_;
  T* rounded_;
  T scale_ = T(0);
  T alpha_ = T(1);
  std::uint32_t history_[kHistory] = {};
  std::uint32_t noise_ = 2463534242u;
  Index far_[kFlips] = {};
  T far_d_[kFlips] = {};
  std::uint32_t nfar_ = 0;
};

template <typename T>
void FeasibilityPump<T>::start() noexcept {
  const ProblemView<T>& p = b_.p_;
  std::uint32_t integers = 0;
  T cnorm = T(0);
  for (Index j = 0; j < b_.n_; ++j) {
    rounded_[j] = p.is_integer(j) ? floor_of(b_.w_.x[j] + T(0.5)) : b_.w_.x[j];
    integers += p.is_integer(j) ? 1u : 0u;
    cnorm += b_.w_.c[j] * b_.w_.c[j];
  }
  if (cnorm > T(0)) {
    T r = T(1);  // sqrt(integers / cnorm) by Newton's iteration (no libm in the solver)
    const T q = static_cast<T>(integers) / cnorm;
    for (int k = 0; k < 30; ++k) r = T(0.5) * (r + q / r);
    scale_ = r;
  }
}

template <typename T>
void FeasibilityPump<T>::set_true_costs() noexcept {
  for (Index j = 0; j < b_.n_; ++j) b_.w_.c[j] = b_.internal_cost(j);
  b_.lp_.costs_changed();
}

template <typename T>
void FeasibilityPump<T>::set_pump_costs(T weight) noexcept {
  for (Index j = 0; j < b_.n_; ++j) {
    T dist = T(0);
    if (b_.p_.is_integer(j)) {
      if (rounded_[j] <= b_.w_.root_lb[j]) {
        dist = T(1);
      } else if (rounded_[j] >= b_.w_.root_ub[j]) {
        dist = T(-1);
      }
    }
    b_.w_.c[j] = (T(1) - weight) * dist + weight * scale_ * b_.internal_cost(j);
  }
  b_.lp_.costs_changed();
}

template <typename T>
void FeasibilityPump<T>::flip(Index j, T v) noexcept {
  rounded_[j] = rounded_[j] > v ? rounded_[j] - T(1) : rounded_[j] + T(1);
  if (rounded_[j] < b_.w_.root_lb[j]) rounded_[j] = b_.w_.root_lb[j];
  if (rounded_[j] > b_.w_.root_ub[j]) rounded_[j] = b_.w_.root_ub[j];
}

template <typename T>
bool FeasibilityPump<T>::try_point() noexcept {
  set_true_costs();
  if (b_.try_incumbent(b_.w_.x)) return true;
  set_pump_costs(alpha_);
  return false;
}

template <typename T>
bool FeasibilityPump<T>::round_lp_point() noexcept {
  const T* x = b_.w_.x;
  bool same = true;
  nfar_ = 0;
  for (Index j = 0; j < b_.n_; ++j) {
    if (!b_.p_.is_integer(j)) {
      rounded_[j] = x[j];
      continue;
    }
    const T r = floor_of(x[j] + T(0.5));
    same = same && r == rounded_[j];
    rounded_[j] = r;
    const T d = abs_of(x[j] - r);
    if (d <= T(0.01)) continue;
    std::uint32_t at = nfar_;
    while (at > 0 && far_d_[at - 1] < d) --at;
    if (at >= kFlips) continue;
    const std::uint32_t last = nfar_ < kFlips ? nfar_ : kFlips - 1;
    for (std::uint32_t k = last; k > at; --k) {
      far_[k] = far_[k - 1];
      far_d_[k] = far_d_[k - 1];
    }
    far_[at] = j;
    far_d_[at] = d;
    if (nfar_ < kFlips) ++nfar_;
  }
  return same;
}

template <typename T>
LpStatus FeasibilityPump<T>::pump_lp(bool primal) noexcept {
  const std::uint32_t before = b_.res_.iterations;
  LpStatus st;
  if (primal) {
    st = b_.lp_.solve_primal();
  } else {
    b_.lp_.sync_nonbasic();
    st = b_.lp_.solve_dual(infinity<T>());
  }
  b_.pump_pivots_ += b_.res_.iterations - before;
  ++b_.res_.pump_lps;
  return st;
}

template <typename T>
LpStatus FeasibilityPump<T>::solve_with_rounding_fixed() noexcept {
  for (Index j = 0; j < b_.n_; ++j) {
    if (b_.p_.is_integer(j)) b_.w_.lb[j] = b_.w_.ub[j] = rounded_[j];
  }
  const LpStatus fixed = pump_lp(false);
  b_.apply_bounds(-1);  // the root's
  return fixed;
}

template <typename T>
void FeasibilityPump<T>::break_cycle(std::uint32_t round, bool same) noexcept {
  eta::detail::Fnv1a32 rounding;
  for (Index j = 0; j < b_.n_; ++j) {
    if (!b_.p_.is_integer(j)) continue;
    rounding.mix(static_cast<std::uint32_t>(static_cast<std::int32_t>(rounded_[j])));
    rounding.mix(j);
  }
  const std::uint32_t h = rounding.value;
  bool seen = false;
  for (std::uint32_t k = 0; k < kHistory; ++k) seen = seen || history_[k] == h;
  history_[round % kHistory] = h;
  if (same) {
    for (std::uint32_t k = 0; k < nfar_; ++k) flip(far_[k], b_.w_.x[far_[k]]);
  } else if (seen) {
    for (Index j = 0; j < b_.n_; ++j) {
      if (!b_.p_.is_integer(j)) continue;
      noise_ ^= noise_ << 13;
      noise_ ^= noise_ >> 17;
      noise_ ^= noise_ << 5;
      const T rho = static_cast<T>(noise_ % 1000u) / T(1000) - T(0.3);  // in [-0.3, 0.7)
      const T v = b_.w_.x[j];
      if (abs_of(v - rounded_[j]) + (rho > T(0) ? rho : T(0)) > T(0.5)) flip(j, v);
    }
  }
}

template <typename T>
void FeasibilityPump<T>::run() noexcept {
  start();
  const std::uint32_t found_before = b_.res_.incumbent_updates;
  for (std::uint32_t round = 0; round < b_.s_.pump_rounds && !b_.has_incumbent_; ++round) {
    alpha_ *= T(0.9);
    set_pump_costs(alpha_);
    if (pump_lp(true) != LpStatus::Optimal) break;
    if (try_point()) break;  // the LP point rounded is feasible
    const bool same = round_lp_point();
    const LpStatus fixed = solve_with_rounding_fixed();
    if (fixed == LpStatus::Optimal && try_point()) break;
    if (fixed == LpStatus::IterationLimit) break;
    break_cycle(round, same);
  }
  b_.res_.pump_incumbents += b_.res_.incumbent_updates - found_before;
  set_true_costs();
  const std::uint32_t before = b_.res_.iterations;
  (void)b_.lp_.solve_primal();
  b_.pump_pivots_ += b_.res_.iterations - before;
}

template <typename T>
void BranchAndBound<T>::pump() noexcept {
  FeasibilityPump<T>(*this).run();
}

template class FeasibilityPump<float>;
template class FeasibilityPump<double>;
template void BranchAndBound<float>::pump() noexcept;
template void BranchAndBound<double>::pump() noexcept;

}  // namespace eta::milp::detail
