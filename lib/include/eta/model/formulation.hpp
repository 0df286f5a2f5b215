// The task-allocation MILP for a set of robots with given knowledge (spec sections 1-2):
// positions x_i, y_i; box and L1 motion budget; every known obstacle avoided (its outside, per
// obstacle); T on the inscribed polygon of the sensing disc; C through a sound hop-indexed
// reachability on direct links (w_ij = 1 only if i and j are connected in the link graph);
// A as an L-infinity disjunction; E by outside-indicators. Every relation goes through the
// presolving encodings of linearize.hpp, so binaries the reachable sets decide never appear.
// Objective: maximise alpha T + beta C + gamma A + delta E (lexicographic weights by default).
// Motion is checked per obstacle only by its end point (outside); the exact rectilinear path
// among all obstacles is checked afterwards (verify_positions, the planner's candidates), and a
// position that fails it is never returned.
#pragma once
#include <cstdint>

#include "eta/milp/model.hpp"
#include "eta/model/evaluator.hpp"
#include "eta/model/geometry.hpp"
#include "eta/model/linearize.hpp"
#include "eta/model/position_search.hpp"
#include "eta/model/world.hpp"

namespace eta::model {

struct FormulationStats {
  std::uint16_t binaries = 0;        ///< binary columns in the MILP
  std::uint16_t binaries_naive = 0;  ///< binaries a formulation without presolve would have
  std::uint16_t rows = 0;
  std::uint16_t cols = 0;
};

struct Formulation {
  milp::Index x[kMaxRobots];  ///< column of robot i's x
  milp::Index y[kMaxRobots];
  Weights weights;
  std::uint8_t hops = 0;  ///< C counts pairs connected through at most this many links
  FormulationStats stats;
};

/// Builds the MILP of w into p (cleared first). weights: all zero -> lexicographic_weights().
/// max_hops: C counts pairs connected through at most this many links (0: any number, i.e.
/// n - 1). Fewer hops stay sound (never claim a pair that is not connected) and cost fewer rows:
/// each hop level adds up to 3 rows per pair and intermediate robot.
/// @retval Status::Ok; InvalidArgument when validate() fails; CapacityExceeded when p is too
///         small (p's build status says so too) or there are more than kMaxRobots robots.
template <typename T>
Status build_formulation(const WorldView<T>& w, const Weights& weights, milp::ProblemView<T>& p,
                         Formulation& out, std::uint8_t max_hops = 0) noexcept;

/// The largest MILP build_formulation() makes of a world with these counts (the size when the
/// bounds leave every relation open; max_hops as build_formulation() reads it): a Problem and
/// Workspace of this size never run out on such a world. Sections as build_formulation() adds
/// them: positions (2 columns, 4 diamond rows), obstacles, T (per target: within per robot, the
/// covered binary and its row), A, E, C's links, then per hop level beyond the first, per pair,
/// a column and two rows per intermediate robot and the pair's reach column and row.
constexpr milp::ProblemSize formulation_size(std::size_t robots, std::size_t targets, std::size_t obstacles,
                                             std::size_t explored, std::size_t max_hops = 0) noexcept {
  const std::size_t n = robots, pairs = n * (n - (n > 0 ? 1 : 0)) / 2;
  const std::size_t hops = max_hops == 0 || max_hops >= n ? (n > 0 ? n - 1 : 0) : max_hops;
  const std::size_t levels = hops >= 2 ? hops - 1 : 0;
  const std::size_t via = n >= 2 ? n - 2 : 0;
  const milp::ProblemSize positions{4, 2, 8};
  const milp::ProblemSize target = within_size(false) * n + milp::ProblemSize{1, 1, n + 1};
  const milp::ProblemSize level = (milp::ProblemSize{2, 1, 4} * via + milp::ProblemSize{1, 1, n}) * pairs;
  return positions * n + outside_size(true) * (n * obstacles) + target * targets + kApartSize * pairs +
         outside_size(false) * (n * explored) + within_size(true) * pairs + level * levels;
}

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
  /// Heuristic calls of a solve (counted by heuristic_calls) that may restart: the first ones.
  std::uint32_t restart_calls = 0xFFFFFFFFu;
  std::uint32_t heuristic_calls = 0;  ///< reset by index_columns()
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

/// Replaces every position that fails the exact reachability check (rectilinear path among all
/// obstacles within speed x tau) by the robot's current position. @return positions replaced.
template <typename T>
std::uint32_t verify_positions(const WorldView<T>& w, Span<Point<T>> positions, PathWorkspace<T>& paths) noexcept;

extern template Status build_formulation(const WorldView<float>&, const Weights&, milp::ProblemView<float>&,
                                         Formulation&, std::uint8_t) noexcept;
extern template Status build_formulation(const WorldView<double>&, const Weights&, milp::ProblemView<double>&,
                                         Formulation&, std::uint8_t) noexcept;
extern template bool index_columns(const milp::ProblemView<float>&, const Formulation&, const WorldView<float>&,
                                   StartView<float>&) noexcept;
extern template bool index_columns(const milp::ProblemView<double>&, const Formulation&, const WorldView<double>&,
                                   StartView<double>&) noexcept;
extern template bool start_solution(const StartView<float>&, Span<const Point<float>>, float*) noexcept;
extern template bool start_solution(const StartView<double>&, Span<const Point<double>>, double*) noexcept;
extern template const float* complete_lp_positions(void*, const float*) noexcept;
extern template const double* complete_lp_positions(void*, const double*) noexcept;
extern template std::uint32_t verify_positions(const WorldView<float>&, Span<Point<float>>,
                                               PathWorkspace<float>&) noexcept;
extern template std::uint32_t verify_positions(const WorldView<double>&, Span<Point<double>>,
                                               PathWorkspace<double>&) noexcept;

}  // namespace eta::model
