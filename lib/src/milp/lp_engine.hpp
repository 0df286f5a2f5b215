// Bounded-variable simplex on a sparse LU factorization of the basis with product-form updates
// (basis_factor.hpp; private to lib/src/milp).
//
// Variables 0..n-1 are the problem's columns, n..n+m-1 the logicals r_i = (A x)_i, so that the
// constraints read [A | -I] (x, r) = 0 with every restriction expressed as a variable bound.
// The slack basis (all logicals) is always nonsingular. Costs are minimised.
#pragma once
#include <cstdint>

#include "basis_factor.hpp"
#include "eta/milp/solver.hpp"

namespace eta::milp::detail {

enum VarState : std::uint8_t { kBasic = 0, kAtLower = 1, kAtUpper = 2, kAtZero = 3 };

enum class LpStatus : std::uint8_t {
  Optimal,
  Infeasible,
  Unbounded,
  IterationLimit,
  Numerical,
  Cutoff,      ///< dual simplex: the objective passed the cutoff (the node can be pruned)
  NeedPrimal,  ///< dual simplex: the basis is not dual feasible and cannot be made so by flips
  PivotCap,    ///< dual simplex: the call's own pivot cap was reached (objective() is still a
               ///< valid lower bound: the basis stays dual feasible)
};

template <typename T>
class LpEngine {
 public:
  /// A is read from p by rows, and copied by columns into the workspace. @pre p fits the
  /// workspace. Counters (pivots, factorizations, factor pool peak) go to `counters`.
  LpEngine(const ProblemView<T>& p, const WorkspaceView<T>& ws, const Settings<T>& settings,
           Result<T>* counters) noexcept;

  /// All logicals basic, columns nonbasic at a finite bound (or at zero when free).
  void set_slack_basis() noexcept;
  /// Puts every nonbasic variable at a bound that exists after a change of lb/ub.
  void sync_nonbasic() noexcept;

  /// Primal simplex (composite phase 1 + phase 2) from the current basis.
  LpStatus solve_primal() noexcept;
  /// Dual simplex from the current basis; stops early (Cutoff) once the objective exceeds cutoff,
  /// or (PivotCap) after max_pivots pivots of this call.
  LpStatus solve_dual(T cutoff, std::uint32_t max_pivots = 0xFFFFFFFFu) noexcept;

  /// The problem gained rows (cuts; their logicals' bounds already in lb/ub): their logicals
  /// enter the basis (which stays nonsingular and dual feasible), to be re-factorized.
  void rows_added() noexcept {
    const Index old_m = m_;
    m_ = p_.rows();
    factor_.rows_added();
    for (Index i = old_m; i < m_; ++i) {
      w_.head[i] = static_cast<Index>(n_ + i);
      w_.var_state[n_ + i] = kBasic;
    }
    stale_ = true;
    duals_fresh_ = false;
  }
  /// The caller changed the costs (w_.c): the reduced costs kept for a warm start are stale.
  void costs_changed() noexcept { duals_fresh_ = false; }

  /// c'x over the columns (internal minimising costs).
  T objective() const noexcept;

  /// True once a factorization did not fit the factor pool (sticky for this solve).
  bool factor_full() const noexcept { return factor_full_; }
  /// Peak use of the factor pool so far [entries].
  std::uint32_t factor_peak() const noexcept { return factor_.peak(); }
  Index rows() const noexcept { return m_; }
  Index cols() const noexcept { return n_; }

 private:
  std::uint32_t nvars() const noexcept { return std::uint32_t{n_} + m_; }
  bool refactor() noexcept;
  /// The factorization must be rebuilt before the next solve with it (update count or pool).
  bool needs_refactor() const noexcept { return stale_ || updates_ >= s_.refactor_period; }
  void compute_primal() noexcept;
  void compute_duals(bool phase1) noexcept;
  void ftran(std::uint32_t q, T* out) noexcept;
  void pivot_row(std::uint32_t r) noexcept;
  void update_basis(std::uint32_t r, const T* alpha) noexcept;
  void set_basic(std::uint32_t r, std::uint32_t entering, std::uint32_t leaving) noexcept;
  bool make_dual_feasible() noexcept;
  // The dual simplex's steps (solve_dual).
  /// Primal values and reduced costs recomputed (after a fresh factorization when asked), then
  /// made dual feasible by bound flips. @return false when the factorization or the flips fail.
  bool restart_dual(bool fresh_factor) noexcept;
  /// The basis position with the largest bound violation (m_: none).
  std::uint32_t dual_leaving_row() const noexcept;
  /// After pivot_row(): the entering variable by the two-pass (Harris) ratio test on the pivot
  /// row, moving x_leaving towards its violated bound (below: its lower). nvars(): none.
  std::uint32_t dual_entering(bool below) const noexcept;
  /// The reduced costs, the primal values and the basis after the pivot (r, q).
  void dual_pivot_step(std::uint32_t r, std::uint32_t q, bool below, const T* alpha, T arq) noexcept;
  // The primal simplex's steps (solve_primal).
  /// Dantzig pricing (Bland's smallest index when bland): the entering variable and its
  /// direction (+1 up, -1 down). nvars(): none.
  std::uint32_t primal_entering(bool bland, T* dir) const noexcept;
  /// The Harris two-pass ratio test (Bland: exact minimum, smallest index) on x_B - dir t alpha:
  /// the leaving position (m_: none), its step t and the bound it leaves at.
  std::uint32_t primal_leaving(const T* alpha, T dir, bool phase1, bool bland, T* t, bool* to_upper) const noexcept;
  /// q moves by dir t, the basic values with it; r: the leaving position (leaving at its upper
  /// bound when to_upper), m_: a bound flip of q.
  void primal_step(std::uint32_t q, T dir, T t, std::uint32_t r, bool to_upper, const T* alpha) noexcept;
  void perturb_bounds(std::uint32_t round) noexcept;
  void restore_bounds() noexcept;
  T nonbasic_value(std::uint32_t j) const noexcept;
  void set_nonbasic_at_bound(std::uint32_t j) noexcept;
  T infeasibility(std::uint32_t j) const noexcept;
  T primal_ratio(std::uint32_t j, T delta, bool phase1, T slack, bool* to_upper) const noexcept;
  T dual_pivot(std::uint32_t j, bool below) const noexcept;  ///< >0 below lb, <0 above ub, 0 inside
  /// Entry j of the pivot row (after pivot_row): columns stored, logicals from rho.
  T alpha_at(std::uint32_t j) const noexcept { return j < n_ ? w_.alpha_row[j] : -w_.work_y[j - n_]; }
  /// True bounds while the primal simplex perturbs the working ones (logicals: the row's).
  T true_lb(std::uint32_t j) const noexcept { return j < n_ ? w_.lb_save[j] : p_.row_lo(static_cast<Index>(j - n_)); }
  T true_ub(std::uint32_t j) const noexcept { return j < n_ ? w_.ub_save[j] : p_.row_hi(static_cast<Index>(j - n_)); }
  bool budget_left() const noexcept { return counters_->iterations < iteration_limit_; }

  const ProblemView<T>& p_;
  WorkspaceView<T> w_;
  const Settings<T>& s_;
  Index m_;
  Index n_;
  Result<T>* counters_;
  BasisFactor<T> factor_;
  std::uint32_t iteration_limit_;
  std::uint32_t updates_ = 0;  ///< basis updates since the last factorization
  bool stale_ = true;          ///< the factorization does not describe the current basis
  std::uint32_t row_nnz_ = 0;  ///< pivot_row: nonbasic variables with a nonzero entry (in w_.pattern)
  bool factor_full_ = false;
  bool duals_fresh_ = false;   ///< d holds the phase-2 reduced costs of the current basis
};

extern template class LpEngine<float>;
extern template class LpEngine<double>;

}  // namespace eta::milp::detail
