// The planner's primal heuristic (see heuristic.hpp): LP positions moved, searched and restarted,
// then completed into a MILP point.
#include "eta/model/heuristic.hpp"

#include "eta/detail/numeric.hpp"

namespace eta::model {
namespace {

using milp::Index;
using milp::kNoIndex;

template <typename T>
constexpr T start_tol() noexcept {
  return sizeof(T) >= 8 ? T(1e-9) : T(1e-5);
}

template <typename T>
T activity(const milp::ProblemView<T>& p, Index r, const T* x) noexcept {
  T a = 0;
  for (std::uint32_t k = p.row_begin(r); k < p.row_end(r); ++k) a += p.entry_value(k) * x[p.entry_col(k)];
  return a;
}
template <typename T>
bool row_holds(const milp::ProblemView<T>& p, Index r, const T* x) noexcept {
  const T a = activity(p, r, x);
  return a >= p.row_lo(r) - start_tol<T>() && a <= p.row_hi(r) + start_tol<T>();
}
/// Every row with column j holds (row `except` is not checked).
template <typename T>
bool rows_of_hold(const StartView<T>& s, Index j, Index except, const T* x) noexcept {
  for (std::uint32_t k = s.col_start[j]; k < s.col_start[j + 1]; ++k) {
    const Index r = s.col_rows[k];
    if (r != except && !row_holds(*s.problem, r, x)) return false;
  }
  return true;
}

/// Changes made by one greedy attempt, for undoing it.
template <typename T>
struct Undo {
  Index col[24];
  T old[24];
  std::size_t n = 0;
  bool set(T* x, Index j, T v) noexcept {
    if (n == 24) return false;
    col[n] = j;
    old[n++] = x[j];
    x[j] = v;
    return true;
  }
  void revert(T* x) noexcept {
    while (n > 0) {
      --n;
      x[col[n]] = old[n];
    }
  }
};

/// Repairs row r by raising binaries of r (0 -> 1) whose other rows stay satisfied.
template <typename T>
bool repair(const StartView<T>& sv, Index r, Index skip, T* x, Undo<T>& undo) noexcept {
  const milp::ProblemView<T>& p = *sv.problem;
  for (std::uint32_t k = p.row_begin(r); k < p.row_end(r) && !row_holds(p, r, x); ++k) {
    const Index j = p.entry_col(k);
    if (j == skip || !p.is_integer(j) || x[j] != T(0) || p.col_ub(j) < T(1)) continue;
    const T a = activity(p, r, x);
    const T v = p.entry_value(k);
    const bool helps = (a < p.row_lo(r) && v > 0) || (a > p.row_hi(r) && v < 0);
    if (!helps) continue;
    const std::size_t mark = undo.n;
    if (!undo.set(x, j, T(1))) return false;
    if (!rows_of_hold(sv, j, r, x)) {
      while (undo.n > mark) {  // undo just this one
        --undo.n;
        x[undo.col[undo.n]] = undo.old[undo.n];
      }
    }
  }
  return row_holds(p, r, x);
}

}  // namespace

template <typename T>
bool index_columns(const milp::ProblemView<T>& p, const Formulation& f, const WorldView<T>& w, StartView<T>& s) noexcept {
  s.problem = nullptr;
  if (p.cols() > s.max_cols || p.nnz() > s.max_nnz) return false;
  for (Index j = 0; j <= p.cols(); ++j) s.col_start[j] = 0;
  for (std::uint32_t k = 0; k < p.nnz(); ++k) ++s.col_start[p.entry_col(k) + 1u];
  for (Index j = 0; j < p.cols(); ++j) s.col_start[j + 1] += s.col_start[j];
  // Fill by rows in order, so each column's rows ascend; col_start[j] walks to col_start[j + 1].
  for (Index r = 0; r < p.rows(); ++r) {
    for (std::uint32_t k = p.row_begin(r); k < p.row_end(r); ++k) s.col_rows[s.col_start[p.entry_col(k)]++] = r;
  }
  for (Index j = p.cols(); j > 0; --j) s.col_start[j] = s.col_start[j - 1];
  s.col_start[0] = 0;
  s.problem = &p;
  s.formulation = &f;
  s.world = w;
  s.heuristic_calls = 0;
  s.scorings = 0;
  return true;
}

template <typename T>
bool start_solution(const StartView<T>& sv, Span<const Point<T>> positions, T* x) noexcept {
  if (sv.problem == nullptr || sv.formulation == nullptr) return false;
  const milp::ProblemView<T>& p = *sv.problem;
  const Formulation& f = *sv.formulation;
  for (Index j = 0; j < p.cols(); ++j) x[j] = detail::max_of(p.col_lb(j), detail::min_of(p.col_ub(j), T(0)));
  for (std::size_t i = 0; i < positions.size() && i < kMaxRobots; ++i) {
    if (f.x[i] == kNoIndex || f.y[i] == kNoIndex) return false;
    x[f.x[i]] = detail::max_of(p.col_lb(f.x[i]), detail::min_of(p.col_ub(f.x[i]), positions[i].x));
    x[f.y[i]] = detail::max_of(p.col_lb(f.y[i]), detail::min_of(p.col_ub(f.y[i]), positions[i].y));
  }
  // Hard rows first (an obstacle's "one side holds").
  for (Index r = 0; r < p.rows(); ++r) {
    Undo<T> undo;
    if (!row_holds(p, r, x) && !repair(sv, r, kNoIndex, x, undo)) return false;
  }
  // Closure: every 0/1 column that does not lower the objective goes to 1 where all its rows
  // still hold (links, then the reach columns they allow, side indicators, then the relations'
  // indicators), until nothing changes; the positions stay.
  const bool maximize = p.sense() == milp::Sense::Maximize;
  const auto is_position = [&](Index j) {
    for (std::size_t i = 0; i < positions.size() && i < kMaxRobots; ++i) {
      if (f.x[i] == j || f.y[i] == j) return true;
    }
    return false;
  };
  for (int pass = 0; pass < 4; ++pass) {
    bool raised = false;
    for (Index j = 0; j < p.cols(); ++j) {
      const T c = maximize ? p.cost(j) : -p.cost(j);
      if (!(c >= 0) || x[j] != T(0) || p.col_lb(j) != T(0) || p.col_ub(j) != T(1) || is_position(j)) continue;
      x[j] = T(1);
      if (rows_of_hold(sv, j, kNoIndex, x)) {
        raised = true;
      } else {
        x[j] = T(0);
      }
    }
    if (!raised) break;
  }
  // Greedy: raise each objective column (maximising) where repairs keep every row satisfied.
  for (Index j = 0; j < p.cols(); ++j) {
    const T c = maximize ? p.cost(j) : -p.cost(j);
    if (!(c > 0) || x[j] != T(0) || p.col_ub(j) < T(1)) continue;
    Undo<T> undo;
    (void)undo.set(x, j, T(1));
    bool ok = true;
    for (std::uint32_t k = sv.col_start[j]; k < sv.col_start[j + 1] && ok; ++k) {
      const Index r = sv.col_rows[k];
      if (!row_holds(p, r, x)) ok = repair(sv, r, j, x, undo);
    }
    // A repair may only have broken rows of the columns it raised.
    for (std::size_t u = 0; u < undo.n && ok; ++u) ok = rows_of_hold(sv, undo.col[u], kNoIndex, x);
    if (!ok) undo.revert(x);
  }
  return true;
}

template <typename T>
const T* complete_lp_positions(void* ctx, const T* lp_x) noexcept {
  auto* sv = static_cast<StartView<T>*>(ctx);
  if (sv == nullptr || sv->formulation == nullptr || sv->problem == nullptr) return nullptr;
  const std::size_t n = sv->world.robots.size();
  if (n > kMaxRobots) return nullptr;
  const Formulation& f = *sv->formulation;
  Point<T> at[kMaxRobots];
  const Span<Point<T>> span(at, n);
  // The scorings this call may spend: search_evaluations per search, within what the solve's
  // budget has left.
  const auto allowance = [sv]() {
    const std::uint32_t left = sv->scorings < sv->scoring_budget ? sv->scoring_budget - sv->scorings : 0u;
    return sv->search_evaluations < left ? sv->search_evaluations : left;
  };
  if (sv->search_evaluations == 0 || allowance() < 2) {
    for (std::size_t i = 0; i < n; ++i) at[i] = Point<T>{lp_x[f.x[i]], lp_x[f.y[i]]};
  } else {
    const Descent descent = sv->search_restarts > 0 ? Descent::Staged : Descent::Sweep;
    feasible_positions(sv->world, f, *sv->problem, lp_x, span);
    PositionScore<T> s = improve_positions(sv->world, f, *sv->problem, span, allowance(), sv->relations, descent, &sv->scorings);
    if (sv->heuristic_calls == 0 && allowance() >= 2) {
      Point<T> here[kMaxRobots];
      for (std::size_t i = 0; i < n; ++i) here[i] = sv->world.robots[i].pos;
      const PositionScore<T> h = improve_positions(sv->world, f, *sv->problem, Span<Point<T>>(here, n), allowance(),
                                                   sv->relations, descent, &sv->scorings);
      if (better(h, s)) {
        for (std::size_t i = 0; i < n; ++i) at[i] = here[i];
        s = h;
      }
      // A start that spreads the team: each robot at its most valuable frontier (new ground;
      // the frontiers were chosen so that the robots claim different ground), the others where
      // they are.
      if (sv->world.frontiers.size() > 0 && allowance() >= 2) {
        std::uint8_t best[kMaxRobots] = {};
        for (std::size_t i = 0; i < n; ++i) here[i] = sv->world.robots[i].pos;
        for (const Frontier<T>& fr : sv->world.frontiers) {
          if (fr.robot < n && fr.value > best[fr.robot]) {
            best[fr.robot] = fr.value;
            here[fr.robot] = fr.pos;
          }
        }
        clip_positions(sv->world, f, *sv->problem, Span<Point<T>>(here, n));
        const PositionScore<T> g = improve_positions(sv->world, f, *sv->problem, Span<Point<T>>(here, n), allowance(),
                                                     sv->relations, descent, &sv->scorings);
        if (better(g, s)) {
          for (std::size_t i = 0; i < n; ++i) at[i] = here[i];
          s = g;
        }
      }
    }
    // Restarts only where the node's LP bound leaves room above the positions found.
    if (sv->search_restarts > 0 && sv->heuristic_calls < sv->restart_calls && s.weighted != kUnscored) {
      const milp::ProblemView<T>& p = *sv->problem;
      T bound = p.objective_offset();
      for (Index j = 0; j < p.cols(); ++j) bound += p.cost(j) * lp_x[j];
      if (static_cast<T>(s.weighted) + T(0.5) < bound) {
        // Other kicks at each call of a solve, the same on every run.
        const std::uint32_t seed = 12345u + sv->heuristic_calls * 7919u;
        const std::uint32_t left = sv->scorings < sv->scoring_budget ? sv->scoring_budget - sv->scorings : 0u;
        s = restart_positions(sv->world, f, p, span, s, sv->search_restarts, sv->search_evaluations, seed, sv->relations,
                              sv->scoring_budget == kNoScoringLimit ? kNoScoringLimit : left, &sv->scorings,
                              sv->search_stall);
      }
    }
  }
  ++sv->heuristic_calls;
  return start_solution(*sv, Span<const Point<T>>(at, n), sv->heuristic_x) ? sv->heuristic_x : nullptr;
}

template bool index_columns(const milp::ProblemView<float>&, const Formulation&, const WorldView<float>&,
                            StartView<float>&) noexcept;
template bool index_columns(const milp::ProblemView<double>&, const Formulation&, const WorldView<double>&,
                            StartView<double>&) noexcept;
template bool start_solution(const StartView<float>&, Span<const Point<float>>, float*) noexcept;
template bool start_solution(const StartView<double>&, Span<const Point<double>>, double*) noexcept;
template const float* complete_lp_positions(void*, const float*) noexcept;
template const double* complete_lp_positions(void*, const double*) noexcept;

}  // namespace eta::model
