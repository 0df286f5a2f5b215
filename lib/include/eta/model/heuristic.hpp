// The planner's primal heuristic, above the formulation and the position search: it turns a
// node's LP point into a MILP point of the same objective. complete_lp_positions() is the
// solver's milp::HeuristicFn: the LP's positions moved into the robots' feasible sets, improved
// by the position search (the first call of a solve also searches from where the robots are),
// restarted where the LP bound leaves room, then completed by start_solution().
#pragma once
#include <cstdint>

#include "eta/milp/model.hpp"
#include "eta/model/formulation.hpp"
#include "eta/model/position_search.hpp"
#include "eta/model/world.hpp"

namespace eta::model {

/// Scratch for start_solution(): a column-wise index of the problem and two points; and what
/// complete_lp_positions() searches with.
template <typename T>
struct StartView {
  T* x = nullptr;                      ///< [cols] the completed point
  T* heuristic_x = nullptr;            ///< [cols] the heuristic's point
  std::uint32_t* col_start = nullptr;  ///< [cols + 1]
  milp::Index* col_rows = nullptr;     ///< [nnz]
  milp::Index max_cols = 0;
  std::uint32_t max_nnz = 0;
  const milp::ProblemView<T>* problem = nullptr;  ///< set by index_columns()
  const Formulation* formulation = nullptr;       ///< set by index_columns()
  WorldView<T> world{};                           ///< set by index_columns(): the world p encodes
  RelationView<T> relations{};  ///< improve_positions()'s scratch
  /// Scorings improve_positions() may spend per heuristic call (0: the LP's positions as they are).
  std::uint32_t search_evaluations = 0;
  /// Restarts (restart_positions()) per heuristic call whose positions score below the node's
  /// LP bound; > 0 also makes every descent Staged. 0: one Sweep descent (per start).
  std::uint32_t search_restarts = 0;
  /// A restart's descent ends after this many scorings without a kept move (0: at its allowance).
  std::uint32_t search_stall = 0;
  /// Heuristic calls of a solve (counted by heuristic_calls) that may restart: the first ones.
  std::uint32_t restart_calls = 0xFFFFFFFFu;
  std::uint32_t heuristic_calls = 0;  ///< reset by index_columns()
  /// Scorings all heuristic calls of this solve may spend together (kNoScoringLimit: no bound
  /// beyond search_evaluations per call); a call with fewer than 2 left completes the LP's
  /// positions as they are.
  std::uint32_t scoring_budget = kNoScoringLimit;
  std::uint32_t scorings = 0;  ///< scorings spent by this solve's heuristic calls (reset by index_columns())
};
/// Robots: the most robots a problem has whose positions the heuristic searches (more: the LP's
/// positions are completed as they are).
template <typename T, std::size_t C, std::size_t NZ, std::size_t Robots = kMaxRobots>
struct StartWorkspace {
  T x[C];
  T heuristic_x[C];
  std::uint32_t col_start[C + 1];
  milp::Index col_rows[NZ];
  RelationWorkspace<T, Robots> relations;
  constexpr StartView<T> view() noexcept {
    StartView<T> v{};
    v.x = x;
    v.heuristic_x = heuristic_x;
    v.col_start = col_start;
    v.col_rows = col_rows;
    v.max_cols = static_cast<milp::Index>(C);
    v.max_nnz = static_cast<std::uint32_t>(NZ);
    v.relations = relations.view();
    return v;
  }
};

/// Indexes p (built from w as f) by columns into s. @return false when it does not fit.
template <typename T>
bool index_columns(const milp::ProblemView<T>& p, const Formulation& f, const WorldView<T>& w, StartView<T>& s) noexcept;

/// A feasible point with the robots at `positions` (where they are now is always feasible):
/// every binary 0 except what a hard constraint needs, then, greedily, each objective column
/// raised to 1 where raising one binary per violated row repairs it. @pre index_columns(s).
/// @return false when no feasible completion was found.
template <typename T>
bool start_solution(const StartView<T>& s, Span<const Point<T>> positions, T* x) noexcept;

/// Settings::heuristic for a formulation (ctx: a StartView): the LP's positions, moved into the
/// robots' feasible sets and improved by improve_positions() (the first call also searches from
/// where the robots are), then by restart_positions() where s.search_restarts asks, the call is
/// one of the first s.restart_calls and the LP bound leaves room, completed by start_solution().
template <typename T>
const T* complete_lp_positions(void* ctx, const T* lp_x) noexcept;

extern template bool index_columns(const milp::ProblemView<float>&, const Formulation&, const WorldView<float>&,
                                   StartView<float>&) noexcept;
extern template bool index_columns(const milp::ProblemView<double>&, const Formulation&, const WorldView<double>&,
                                   StartView<double>&) noexcept;
extern template bool start_solution(const StartView<float>&, Span<const Point<float>>, float*) noexcept;
extern template bool start_solution(const StartView<double>&, Span<const Point<double>>, double*) noexcept;
extern template const float* complete_lp_positions(void*, const float*) noexcept;
extern template const double* complete_lp_positions(void*, const double*) noexcept;

}  // namespace eta::model
