#include "eta/model/position_search.hpp"

#include "eta/model/formulation.hpp"

#include "eta/detail/numeric.hpp"
#include "eta/model/linearize.hpp"

namespace eta::model {
namespace {

using detail::abs_of;
using detail::max_of;
using detail::min_of;

/// The smallest step a move takes, as a fraction of the robot's budget: b / 2^(kSteps - 1).
constexpr int kSteps = 5;
/// Steps of a pair move: half the smaller budget, then halves of that.
constexpr int kPairSteps = 3;
/// How far past a relation's boundary a repair move lands [m] (float rounding must not undo it).
template <typename T>
constexpr T kPast = T(1e-3);
/// Compass directions of L1 length 1.
constexpr double kDirX[8] = {1, -1, 0, 0, 0.5, -0.5, 0.5, -0.5};
constexpr double kDirY[8] = {0, 0, 1, -1, 0.5, 0.5, -0.5, -0.5};


/// Where robot i may end: the columns' bounds and the L1 budget around its position.
template <typename T>
struct Reach {
  Point<T> pos;
  T budget;
  T x0, x1, y0, y1;
  Point<T> clip(Point<T> q) const noexcept {
    T dx = q.x - pos.x, dy = q.y - pos.y;
    const T l1 = abs_of(dx) + abs_of(dy);
    if (l1 > budget) {
      const T k = l1 > T(0) ? budget / l1 : T(0);
      dx *= k;
      dy *= k;
    }
    return Point<T>{max_of(x0, min_of(x1, pos.x + dx)), max_of(y0, min_of(y1, pos.y + dy))};
  }
};

template <typename T>
Reach<T> reach_of(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p, std::size_t i) noexcept {
  const Robot<T>& r = w.robots[i];
  return Reach<T>{r.pos, r.speed * w.tau, p.col_lb(f.x[i]), p.col_ub(f.x[i]), p.col_lb(f.y[i]), p.col_ub(f.y[i])};
}

template <typename T>
bool clear_of_obstacles(const WorldView<T>& w, const Point<T>& q) noexcept {
  for (const Rect<T>& o : w.obstacles) {
    if (outside_depth(q, o, true) > T(0)) return false;
  }
  return true;
}

}  // namespace

namespace {

// A robot's relation values, in the order the search's early rejection reads them (T, C, the
// rest): its targets, its links, then its apart pairs, explored rectangles and frontiers.
template <typename T>
void fill_cover(const WorldView<T>& w, const Point<T>* at, const RelationView<T>& rel, std::size_t i) noexcept {
  // Raw pointers in the loops below: the indices are in range by their bounds (Span's checked
  // operator[] costs a compare per access in the search's innermost loops).
  const T sensing = w.robots[i].sensing;
  const Target<T>* targets = w.targets.data();
  T* cover = rel.cover + i * rel.max_targets;
  for (std::size_t k = 0; k < w.targets.size(); ++k) cover[k] = within_excess(at[i], targets[k].pos, sensing);
}
template <typename T>
void fill_links(const WorldView<T>& w, const Point<T>* at, std::size_t n, const RelationView<T>& rel, std::size_t i) noexcept {
  const Robot<T>* robots = w.robots.data();
  const T comm = robots[i].comm;
  for (std::size_t j = 0; j < n; ++j) {
    if (j == i) continue;
    rel.link[i * rel.max_robots + j] = rel.link[j * rel.max_robots + i] = within_excess(at[i], at[j], min_of(comm, robots[j].comm));
  }
}
template <typename T>
void fill_rest(const WorldView<T>& w, const Point<T>* at, std::size_t n, const RelationView<T>& rel, std::size_t i) noexcept {
  const Robot<T>* robots = w.robots.data();
  const T sensing = robots[i].sensing;
  for (std::size_t j = 0; j < n; ++j) {
    if (j == i) continue;
    rel.apart[i * rel.max_robots + j] = rel.apart[j * rel.max_robots + i] = apart_shortfall(at[i], at[j], sensing + robots[j].sensing);
  }
  const Rect<T>* explored = w.explored.data();
  for (std::size_t r = 0; r < w.explored.size(); ++r) rel.depth[i * rel.max_explored + r] = outside_depth(at[i], explored[r], false);
  const std::uint8_t* mine = rel.frontiers_of + i * kFrontiersPerRobot;
  const Frontier<T>* frontiers = w.frontiers.data();
  for (std::size_t k = 0; k < kFrontiersPerRobot && mine[k] < w.frontiers.size(); ++k) {
    rel.inside[mine[k]] = inside_excess(at[i], frontiers[mine[k]].square());
  }
}
/// Recomputes every relation value of robot i (its row and column of the pair tables).
template <typename T>
void fill_robot(const WorldView<T>& w, const Point<T>* at, std::size_t n, const RelationView<T>& rel,
                std::size_t i) noexcept {
  fill_cover(w, at, rel, i);
  fill_links(w, at, n, rel, i);
  fill_rest(w, at, n, rel, i);
}

/// The values fill_robot() writes for robot i, saved to undo a rejected move: a view of one of
/// the two slots of rel.undo (cover, link, apart, depth, then inside, at the view's capacities).
/// In the parts fill_cover(), fill_links() and fill_rest() write (a move rejected after its
/// targets saves and restores its cover values only).
template <typename T>
struct SavedRobot {
  T* cover = nullptr;
  T* link = nullptr;
  T* apart = nullptr;
  T* depth = nullptr;
  T* inside = nullptr;  ///< robot i's frontiers', in the world's order
  SavedRobot(const RelationView<T>& rel, std::size_t slot) noexcept
      : cover(rel.undo + slot * undo_stride(rel.max_robots, rel.max_targets, rel.max_explored)),
        link(cover + rel.max_targets),
        apart(link + rel.max_robots),
        depth(apart + rel.max_robots),
        inside(depth + rel.max_explored) {}
  void save_cover(const WorldView<T>& w, const RelationView<T>& rel, std::size_t i) const noexcept {
    const T* from = rel.cover + i * rel.max_targets;
    for (std::size_t k = 0; k < w.targets.size(); ++k) cover[k] = from[k];
  }
  void save_links(std::size_t n, const RelationView<T>& rel, std::size_t i) const noexcept {
    const T* from = rel.link + i * rel.max_robots;
    for (std::size_t j = 0; j < n; ++j) link[j] = from[j];
  }
  void save_rest(const WorldView<T>& w, std::size_t n, const RelationView<T>& rel, std::size_t i) const noexcept {
    const T* from = rel.apart + i * rel.max_robots;
    for (std::size_t j = 0; j < n; ++j) apart[j] = from[j];
    for (std::size_t r = 0; r < w.explored.size(); ++r) depth[r] = rel.depth[i * rel.max_explored + r];
    const std::uint8_t* mine = rel.frontiers_of + i * kFrontiersPerRobot;
    for (std::size_t k = 0; k < kFrontiersPerRobot && mine[k] < w.frontiers.size(); ++k) inside[k] = rel.inside[mine[k]];
  }
  void restore_cover(const WorldView<T>& w, const RelationView<T>& rel, std::size_t i) const noexcept {
    T* to = rel.cover + i * rel.max_targets;
    for (std::size_t k = 0; k < w.targets.size(); ++k) to[k] = cover[k];
  }
  void restore_links(std::size_t n, const RelationView<T>& rel, std::size_t i) const noexcept {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) rel.link[i * rel.max_robots + j] = rel.link[j * rel.max_robots + i] = link[j];
    }
  }
  void restore_rest(const WorldView<T>& w, std::size_t n, const RelationView<T>& rel, std::size_t i) const noexcept {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) rel.apart[i * rel.max_robots + j] = rel.apart[j * rel.max_robots + i] = apart[j];
    }
    for (std::size_t r = 0; r < w.explored.size(); ++r) rel.depth[i * rel.max_explored + r] = depth[r];
    const std::uint8_t* mine = rel.frontiers_of + i * kFrontiersPerRobot;
    for (std::size_t k = 0; k < kFrontiersPerRobot && mine[k] < w.frontiers.size(); ++k) rel.inside[mine[k]] = inside[k];
  }
};

// The terms below are inlined into their two callers, total() and below()'s steps, so that a
// scoring stays one frame deep (the M4 stack bound).

/// T: targets with enough robots within their polygons; a miss adds alpha times the smallest
/// excesses still needed to *shortfall (shortfall nullptr: the count only; so in each term below).
template <typename T>
__attribute__((always_inline)) inline std::int64_t covered_term(const WorldView<T>& w, std::size_t n, const RelationView<T>& rel, T alpha, T* shortfall) noexcept {
  std::int64_t covered = 0;
  for (std::size_t k = 0; k < w.targets.size(); ++k) {
    std::uint32_t within = 0;
    for (std::size_t i = 0; i < n; ++i) within += rel.cover[i * rel.max_targets + k] <= T(0) ? 1u : 0u;
    const std::uint32_t need = w.targets.data()[k].required;  // k < size: unchecked
    if (within >= need) {
      ++covered;
      continue;
    }
    if (shortfall == nullptr) continue;
    bool used[kMaxRobots] = {};  // the (need - within) smallest finite excesses, by repeated minimum
    for (std::uint32_t q = within; q < need; ++q) {
      std::size_t least = n;
      for (std::size_t i = 0; i < n; ++i) {
        const T e = rel.cover[i * rel.max_targets + k];
        if (!used[i] && e > T(0) && e < milp::infinity<T>() && (least == n || e < rel.cover[least * rel.max_targets + k])) least = i;
      }
      if (least == n) break;
      used[least] = true;
      *shortfall += alpha * rel.cover[least * rel.max_targets + k];
    }
  }
  return covered;
}

/// A: pairs whose discs are apart; the others add gamma times their shortfall.
template <typename T>
__attribute__((always_inline)) inline std::int64_t apart_term(std::size_t n, const RelationView<T>& rel, T gamma, T* shortfall) noexcept {
  std::int64_t apart = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const T s = rel.apart[i * rel.max_robots + j];
      if (s <= T(0)) {
        ++apart;
      } else if (shortfall != nullptr) {
        *shortfall += gamma * s;
      }
    }
  }
  return apart;
}

/// C: pairs connected through at most `hops` direct links (link sets as bit words; hops <= 2,
/// the planner's default: a link or a common neighbour, one AND per pair; else from each robot
/// `hops` levels of breadth-first search); the others add beta times their link excess.
template <typename T>
__attribute__((always_inline)) inline std::int64_t connected_term(std::size_t n, std::size_t hops, const RelationView<T>& rel, T beta,
                                                                  T* shortfall) noexcept {
  std::int64_t connected = 0;
  constexpr std::size_t kWords = (kMaxRobots + 63) / 64;
  std::uint64_t adj[kMaxRobots][kWords] = {};
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (rel.link[i * rel.max_robots + j] <= T(0)) {
        adj[i][j / 64] |= std::uint64_t{1} << (j % 64);
        adj[j][i / 64] |= std::uint64_t{1} << (i % 64);
      }
    }
  }
  if (hops <= 2) {  // linked, or both linked to a third robot: one AND per pair
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        bool reached = (adj[i][j / 64] >> (j % 64) & 1u) != 0;
        for (std::size_t wd = 0; hops == 2 && wd < kWords && !reached; ++wd) reached = (adj[i][wd] & adj[j][wd]) != 0;
        const T e = rel.link[i * rel.max_robots + j];
        if (reached) {
          ++connected;
        } else if (shortfall != nullptr && e < milp::infinity<T>()) {
          *shortfall += beta * e;
        }
      }
    }
    return connected;
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t reached[kWords] = {}, frontier[kWords] = {};
    reached[i / 64] = frontier[i / 64] = std::uint64_t{1} << (i % 64);
    for (std::size_t h = 0; h < hops; ++h) {
      std::uint64_t next[kWords] = {};
      bool any = false;
      for (std::size_t wd = 0; wd < kWords; ++wd) {
        for (std::uint64_t bits = frontier[wd]; bits != 0; bits &= bits - 1) {
          const std::size_t k = wd * 64 + static_cast<std::size_t>(__builtin_ctzll(bits));
          for (std::size_t q = 0; q < kWords; ++q) next[q] |= adj[k][q];
        }
      }
      for (std::size_t wd = 0; wd < kWords; ++wd) {
        frontier[wd] = next[wd] & ~reached[wd];
        reached[wd] |= next[wd];
        any = any || frontier[wd] != 0;
      }
      if (!any) break;
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      const T e = rel.link[i * rel.max_robots + j];
      if ((reached[j / 64] >> (j % 64) & 1u) != 0) {
        ++connected;
      } else if (shortfall != nullptr && e < milp::infinity<T>()) {
        *shortfall += beta * e;
      }
    }
  }
  return connected;
}

/// E: explorer-rectangle pairs with the robot outside; the others add delta times their depth.
template <typename T>
__attribute__((always_inline)) inline std::int64_t outside_term(const WorldView<T>& w, std::size_t n, const RelationView<T>& rel, T delta, T* shortfall) noexcept {
  std::int64_t outside = 0;
  const std::size_t explorers = min_of(w.explorer_count(), n);
  for (std::size_t i = 0; i < explorers; ++i) {
    for (std::size_t r = 0; r < w.explored.size(); ++r) {
      const T d = rel.depth[i * rel.max_explored + r];
      if (d <= T(0)) {
        ++outside;
      } else if (shortfall != nullptr) {
        *shortfall += delta * d;
      }
    }
  }
  return outside;
}

/// E, new ground: the values of the frontiers whose robot ends in them; a robot in none adds
/// delta times its least excess.
template <typename T>
__attribute__((always_inline)) inline std::int64_t frontier_term(const WorldView<T>& w, std::size_t n, const RelationView<T>& rel, T delta, T* shortfall) noexcept {
  std::int64_t gained = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool in = false, any = false;
    T least = 0;
    const std::uint8_t* mine = rel.frontiers_of + i * kFrontiersPerRobot;
    for (std::size_t k = 0; k < kFrontiersPerRobot && mine[k] < w.frontiers.size(); ++k) {
      const std::size_t q = mine[k];
      const T e = rel.inside[q];
      if (e <= T(0)) {
        gained += w.frontiers.data()[q].value;  // q < size: unchecked
        in = true;
      } else if (!any || e < least) {
        least = e;
        any = true;
      }
    }
    if (!in && any && shortfall != nullptr) *shortfall += delta * least;
  }
  return gained;
}

/// The score from the relation values of n robots (the shortfall summed in the order T, A, C, E).
template <typename T>
PositionScore<T> total(const WorldView<T>& w, const Formulation& f, std::size_t n, const RelationView<T>& rel) noexcept {
  const Weights& wt = f.weights;
  T shortfall = 0;
  const std::int64_t covered = covered_term(w, n, rel, static_cast<T>(wt.alpha), &shortfall);
  const std::int64_t apart = apart_term(n, rel, static_cast<T>(wt.gamma), &shortfall);
  const std::int64_t connected = connected_term(n, f.hops, rel, static_cast<T>(wt.beta), &shortfall);
  const std::int64_t outside = outside_term(w, n, rel, static_cast<T>(wt.delta), &shortfall) +
                               frontier_term(w, n, rel, static_cast<T>(wt.delta), &shortfall);
  PositionScore<T> s;
  s.weighted = wt.sum(covered, connected, apart, outside);
  s.shortfall = shortfall;
  return s;
}

/// The most that C, A and E can add to a score of n robots, each term at its largest (weights
/// >= 0); -1 where a weight is negative (no bound: every position set is scored in full).
struct TermBounds {
  std::int64_t c = -1, a = -1, e = -1;
};
template <typename T>
TermBounds term_bounds(const WorldView<T>& w, const Formulation& f, std::size_t n) noexcept {
  const Weights& wt = f.weights;
  if (wt.alpha < 0 || wt.beta < 0 || wt.gamma < 0 || wt.delta < 0) return TermBounds{};
  const auto pairs = static_cast<std::int64_t>(n > 1 ? n * (n - 1) / 2 : 0);
  const auto e = static_cast<std::int64_t>(min_of(w.explorer_count(), n) * w.explored.size() + frontier_most(w));
  return TermBounds{wt.beta * pairs, wt.gamma * pairs, wt.delta * e};
}

/// Whether the position set in rel weighs less than `best` whatever its shortfall (then it cannot
/// be better(): total() need not run), from the terms' counts in the lexicographic order T, C, A,
/// E, each with the largest the terms after it can add; in three steps, each reading only the
/// relation values fill_cover(), fill_links() and fill_rest() write (a search fills the next ones
/// only while the answer is no). `sure`: the weight counted so far. Not inlined: their frames and
/// total()'s are never on the stack together (the M4 stack bound).
template <typename T>
__attribute__((noinline)) bool below_after_t(const WorldView<T>& w, const Formulation& f, std::size_t n,
                                             const RelationView<T>& rel, const TermBounds& b, std::int64_t best,
                                             std::int64_t* sure) noexcept {
  if (b.c < 0) return false;
  *sure = f.weights.alpha * covered_term(w, n, rel, T(0), static_cast<T*>(nullptr));
  return *sure + b.c + b.a + b.e < best;
}
template <typename T>
__attribute__((noinline)) bool below_after_c(const Formulation& f, std::size_t n, const RelationView<T>& rel,
                                             const TermBounds& b, std::int64_t best, std::int64_t* sure) noexcept {
  if (b.c < 0) return false;
  *sure += f.weights.beta * connected_term(n, f.hops, rel, T(0), static_cast<T*>(nullptr));
  return *sure + b.a + b.e < best;
}
template <typename T>
__attribute__((noinline)) bool below_after_rest(const WorldView<T>& w, const Formulation& f, std::size_t n,
                                                const RelationView<T>& rel, const TermBounds& b, std::int64_t best,
                                                std::int64_t* sure) noexcept {
  if (b.c < 0) return false;
  *sure += f.weights.gamma * apart_term(n, rel, T(0), static_cast<T*>(nullptr));
  if (*sure + b.e < best) return true;
  *sure += f.weights.delta * (outside_term(w, n, rel, T(0), static_cast<T*>(nullptr)) +
                              frontier_term(w, n, rel, T(0), static_cast<T*>(nullptr)));
  return *sure < best;
}
/// All three steps on relations filled in full.
template <typename T>
bool below(const WorldView<T>& w, const Formulation& f, std::size_t n, const RelationView<T>& rel, const TermBounds& b,
           std::int64_t best) noexcept {
  std::int64_t sure = 0;
  return below_after_t(w, f, n, rel, b, best, &sure) || below_after_c(f, n, rel, b, best, &sure) ||
         below_after_rest(w, f, n, rel, b, best, &sure);
}

/// The world fits the relation scratch, and no robot has more than kFrontiersPerRobot frontiers
/// (what validate() requires, and what SavedRobot keeps to undo a move); then rel.frontiers_of
/// lists each robot's frontiers.
template <typename T>
bool fits_and_index(const WorldView<T>& w, std::size_t n, const RelationView<T>& rel) noexcept {
  if (!(rel.undo != nullptr && rel.frontiers_of != nullptr && n <= rel.max_robots && n <= kMaxRobots &&
        w.targets.size() <= rel.max_targets &&
        w.explored.size() <= rel.max_explored && w.frontiers.size() <= rel.max_frontiers &&
        w.frontiers.size() <= kFrontiersPerRobot * kMaxRobots && w.frontiers.size() < kNoFrontier)) {
    return false;
  }
  for (std::size_t k = 0; k < n * kFrontiersPerRobot; ++k) rel.frontiers_of[k] = kNoFrontier;
  std::uint8_t per_robot[kMaxRobots] = {};
  for (std::size_t q = 0; q < w.frontiers.size(); ++q) {
    const std::size_t i = w.frontiers[q].robot;
    if (i >= n) continue;
    if (per_robot[i] == kFrontiersPerRobot) return false;
    rel.frontiers_of[i * kFrontiersPerRobot + per_robot[i]++] = static_cast<std::uint8_t>(q);
  }
  return true;
}

}  // namespace

template <typename T>
PositionScore<T> score_positions(const WorldView<T>& w, const Formulation& f, Span<const Point<T>> at,
                                 const RelationView<T>& rel) noexcept {
  const std::size_t n = min_of(at.size(), w.robots.size());
  if (!fits_and_index(w, n, rel)) return PositionScore<T>{kUnscored, T(0)};
  for (std::size_t i = 0; i < n; ++i) fill_robot(w, at.data(), n, rel, i);
  return total(w, f, n, rel);
}

template <typename T>
bool weighs_less(const WorldView<T>& w, const Formulation& f, Span<const Point<T>> at, const RelationView<T>& rel,
                 std::int64_t weighted) noexcept {
  const std::size_t n = min_of(at.size(), w.robots.size());
  if (!fits_and_index(w, n, rel)) return false;
  for (std::size_t i = 0; i < n; ++i) fill_robot(w, at.data(), n, rel, i);
  return below(w, f, n, rel, term_bounds(w, f, n), weighted);
}

template <typename T>
void feasible_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p, const T* lp_x,
                        Span<Point<T>> at) noexcept {
  const std::size_t n = min_of(at.size(), w.robots.size());
  for (std::size_t i = 0; i < n; ++i) at[i] = Point<T>{lp_x[f.x[i]], lp_x[f.y[i]]};
  clip_positions(w, f, p, at);
}

template <typename T>
void clip_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p, Span<Point<T>> at) noexcept {
  const std::size_t n = min_of(at.size(), w.robots.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Reach<T> r = reach_of(w, f, p, i);
    const Point<T> q = r.clip(at[i]);
    at[i] = clear_of_obstacles(w, q) ? q : r.pos;
  }
}

namespace {

/// One descent of improve_positions(): the moves of each kind, tried in a fixed order; each
/// method returns false once the scoring budget is spent (the descent then ends).
template <typename T>
class PositionDescent {
 public:
  PositionDescent(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p, Span<Point<T>> at,
                  std::uint32_t max_evaluations, const RelationView<T>& rel, PositionScore<T> start,
                  std::uint32_t stall) noexcept
      : w_(w), f_(f), p_(p), at_(at), rel_(rel), n_(min_of(at.size(), w.robots.size())), explorers_(w.explorer_count()),
        max_evaluations_(max_evaluations), stall_(stall), best_(start), saved_{SavedRobot<T>(rel, 0), SavedRobot<T>(rel, 1)},
        bounds_(term_bounds(w, f, n_)) {}

  /// Passes of every move until a pass improves nothing (or the budget is spent).
  void run(Descent descent) noexcept;
  const PositionScore<T>& best() const noexcept { return best_; }
  std::uint32_t evaluations() const noexcept { return evaluations_; }

 private:
  /// Tries qi for robot i (and qj for robot j, unless j == n_); keeps the move when better.
  bool attempt2(std::size_t i, const Point<T>& qi, std::size_t j, const Point<T>& qj) noexcept;
  bool attempt(std::size_t i, const Point<T>& q) noexcept { return attempt2(i, q, n_, q); }
  /// Robot i alone: towards each target, the repairs of its unmet relations, the compass steps
  /// (Staged: at its level only, which grows when no compass step helps).
  bool single_moves(std::size_t i, bool staged, int* level, bool* level_moved) noexcept;
  /// Repairs: the smallest move along an axis that makes one unmet relation hold (discs apart
  /// from robot j, outside an explored rectangle), just past its boundary.
  bool repairs(std::size_t i, const Reach<T>& r) noexcept;
  /// Robot i to qi (in one of its frontier squares) together with one robot j whose sensing
  /// square it would overlap there, j pushed away from qi just clear of it, along x or along y
  /// (the pair moves that make room; A outranks E, so robot i alone never goes in).
  bool make_room(std::size_t i, const Point<T>& qi) noexcept;
  /// Chains: robot i takes an uncovered target and robot j takes over a target i leaves.
  bool chains() noexcept;
  /// Pairs: two robots step apart (or together) along an axis at once, where one alone cannot
  /// without losing a relation it holds.
  bool pairs() noexcept;
  /// Runs block b of the moves (body() returns false once the budget is spent). A block whose
  /// last run accepted nothing, at the same level and with no move accepted since, would score
  /// the same position sets and reject them all: its scorings are counted, not repeated (the
  /// same positions, score and evaluations as running it).
  template <typename Body>
  bool block(std::size_t b, int level, Body&& body) noexcept;

  const WorldView<T>& w_;
  const Formulation& f_;
  const milp::ProblemView<T>& p_;
  Span<Point<T>> at_;
  const RelationView<T>& rel_;
  std::size_t n_, explorers_;
  std::uint32_t max_evaluations_;
  std::uint32_t stall_;            ///< scorings without a kept move that end the descent (0: no such end)
  std::uint32_t evaluations_ = 1;  ///< the start's scoring counts
  std::uint32_t accepted_ = 0;     ///< moves kept so far
  std::uint32_t last_kept_ = 1;    ///< evaluations_ after the last kept move (the start's scoring)
  /// The scoring count at which the descent ends unless a move is kept first: the allowance, or
  /// stall_ scorings after the last kept move.
  std::uint32_t end() const noexcept {  // no sum that can wrap: any stall_ up to 2^32 - 1
    if (stall_ == 0 || last_kept_ >= max_evaluations_ || stall_ >= max_evaluations_ - last_kept_) return max_evaluations_;
    return last_kept_ + stall_;
  }
  PositionScore<T> best_;
  SavedRobot<T> saved_[2];  ///< views of rel.undo's two slots
  TermBounds bounds_;       ///< for rejecting a move from its terms' counts (below())
};

template <typename T>
bool PositionDescent<T>::attempt2(std::size_t i, const Point<T>& qi, std::size_t j, const Point<T>& qj) noexcept {
  const bool pair = j < n_;
  Point<T>* const at = at_.data();  // i, j < n_: unchecked
  if ((qi.x == at[i].x && qi.y == at[i].y) && (!pair || (qj.x == at[j].x && qj.y == at[j].y))) return true;
  if (!clear_of_obstacles(w_, qi) || (pair && !clear_of_obstacles(w_, qj))) return true;
  const Point<T> oi = at[i], oj = pair ? at[j] : Point<T>{};
  at[i] = qi;
  if (pair) at[j] = qj;
  // The relation values in below()'s order, each part saved for both robots before either's is
  // computed (every saved value is from before the move); a set that must weigh less than the
  // best is rejected before the next part is saved and computed.
  std::int64_t sure = 0;
  saved_[0].save_cover(w_, rel_, i);
  if (pair) saved_[1].save_cover(w_, rel_, j);
  fill_cover(w_, at, rel_, i);
  if (pair) fill_cover(w_, at, rel_, j);
  int parts = 1;  // parts filled: 1 cover, 2 links, 3 the rest
  bool less = below_after_t(w_, f_, n_, rel_, bounds_, best_.weighted, &sure);
  if (!less) {
    saved_[0].save_links(n_, rel_, i);
    if (pair) saved_[1].save_links(n_, rel_, j);
    fill_links(w_, at, n_, rel_, i);
    if (pair) fill_links(w_, at, n_, rel_, j);
    parts = 2;
    less = below_after_c(f_, n_, rel_, bounds_, best_.weighted, &sure);
  }
  if (!less) {
    saved_[0].save_rest(w_, n_, rel_, i);
    if (pair) saved_[1].save_rest(w_, n_, rel_, j);
    fill_rest(w_, at, n_, rel_, i);
    if (pair) fill_rest(w_, at, n_, rel_, j);
    parts = 3;
    less = below_after_rest(w_, f_, n_, rel_, bounds_, best_.weighted, &sure);
  }
  bool keep = false;
  if (!less) {  // else it weighs less: not better()
    const PositionScore<T> s = total(w_, f_, n_, rel_);
    keep = better(s, best_);
    if (keep) best_ = s;
  }
  if (keep) {
    ++accepted_;
    last_kept_ = evaluations_ + 1;
  } else {
    at[i] = oi;
    if (pair) at[j] = oj;
    for (std::size_t k = 0; k < (pair ? 2u : 1u); ++k) {
      const std::size_t r = k == 0 ? i : j;
      saved_[k].restore_cover(w_, rel_, r);
      if (parts >= 2) saved_[k].restore_links(n_, rel_, r);
      if (parts >= 3) saved_[k].restore_rest(w_, n_, rel_, r);
    }
  }
  return ++evaluations_ < end();
}

template <typename T>
bool PositionDescent<T>::repairs(std::size_t i, const Reach<T>& r) noexcept {
  for (std::size_t j = 0; j < n_; ++j) {
    if (j == i) continue;
    const T need = apart_shortfall(at_[i], at_[j], w_.robots[i].sensing + w_.robots[j].sensing);
    if (!(need > T(0))) continue;
    const T dist = need + max_of(abs_of(at_[i].x - at_[j].x), abs_of(at_[i].y - at_[j].y)) + kPast<T>;
    const Point<T> q[4] = {{at_[j].x + dist, at_[i].y}, {at_[j].x - dist, at_[i].y},
                           {at_[i].x, at_[j].y + dist}, {at_[i].x, at_[j].y - dist}};
    for (const Point<T>& c : q) {
      if (!attempt(i, r.clip(c))) return false;
    }
  }
  for (std::size_t ri = 0; i < explorers_ && ri < w_.explored.size(); ++ri) {
    const Rect<T>& e = w_.explored[ri];
    if (!(outside_depth(at_[i], e, false) > T(0))) continue;
    const Rect<T> g = outside_region(e, false);
    const Point<T> q[4] = {{g.lo.x - kPast<T>, at_[i].y}, {g.hi.x + kPast<T>, at_[i].y},
                           {at_[i].x, g.lo.y - kPast<T>}, {at_[i].x, g.hi.y + kPast<T>}};
    for (const Point<T>& c : q) {
      if (!attempt(i, r.clip(c))) return false;
    }
  }
  // New ground: the nearest point of each frontier square robot i is not in, and its corners
  // (1 mm inside): the least move into it, and the ones that keep most room for the others.
  for (const Frontier<T>& f : w_.frontiers) {
    if (f.robot != i || !(inside_excess(at_[i], f.square()) > T(0))) continue;
    const Rect<T> g = inside_region(f.square());
    const T x0 = g.lo.x + kPast<T>, x1 = g.hi.x - kPast<T>, y0 = g.lo.y + kPast<T>, y1 = g.hi.y - kPast<T>;
    const Point<T> q[5] = {{max_of(x0, min_of(x1, at_[i].x)), max_of(y0, min_of(y1, at_[i].y))},
                           {x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}};
    for (const Point<T>& c : q) {
      if (!attempt(i, r.clip(c))) return false;
    }
    if (inside_excess(at_[i], f.square()) > T(0) && !make_room(i, r.clip(q[0]))) return false;
  }
  return true;
}

template <typename T>
bool PositionDescent<T>::make_room(std::size_t i, const Point<T>& qi) noexcept {
  for (std::size_t j = 0; j < n_; ++j) {
    if (j == i) continue;
    const T need = apart_shortfall(qi, at_[j], w_.robots[i].sensing + w_.robots[j].sensing);
    if (!(need > T(0))) continue;
    const Reach<T> rj = reach_of(w_, f_, p_, j);
    if (!(rj.budget > T(0))) continue;
    // Away from qi along each axis, just clear of it.
    const T dist = need + max_of(abs_of(qi.x - at_[j].x), abs_of(qi.y - at_[j].y)) + kPast<T>;
    const Point<T> qj[2] = {{at_[j].x >= qi.x ? qi.x + dist : qi.x - dist, at_[j].y},
                            {at_[j].x, at_[j].y >= qi.y ? qi.y + dist : qi.y - dist}};
    for (const Point<T>& c : qj) {
      if (!attempt2(i, qi, j, rj.clip(c))) return false;
    }
  }
  return true;
}

template <typename T>
bool PositionDescent<T>::single_moves(std::size_t i, bool staged, int* level, bool* level_moved) noexcept {
  const Reach<T> r = reach_of(w_, f_, p_, i);
  if (!(r.budget > T(0)) || (r.x0 >= r.x1 && r.y0 >= r.y1)) return true;
  // The moves that do not depend on the compass level (a Staged descent tries them again at
  // each level): block 2i.
  const bool go = block(2 * i, -1, [&] {
    for (const Target<T>& t : w_.targets) {
      if (!attempt(i, r.clip(t.pos))) return false;
    }
    for (const Frontier<T>& f : w_.frontiers) {
      if (f.robot == i && !attempt(i, r.clip(f.pos))) return false;
    }
    return repairs(i, r);
  });
  if (!go) return false;
  const int first = staged ? level[i] : 0, last = staged ? level[i] + 1 : kSteps;
  const PositionScore<T> before_compass = best_;
  // The compass steps at this level (Sweep: at every level): block 2i + 1.
  const bool compass = block(2 * i + 1, staged ? level[i] : -1, [&] {
    T step = r.budget;
    for (int s = 0; s < first; ++s) step *= T(0.5);
    for (int s = first; s < last && s < kSteps; ++s, step *= T(0.5)) {
      for (int d = 0; d < 8; ++d) {
        const Point<T> q{at_[i].x + step * static_cast<T>(kDirX[d]), at_[i].y + step * static_cast<T>(kDirY[d])};
        if (!attempt(i, r.clip(q))) return false;
      }
    }
    return true;
  });
  if (!compass) return false;
  if (staged && level[i] < kSteps && !better(best_, before_compass)) {
    ++level[i];
    *level_moved = true;
  }
  return true;
}

template <typename T>
bool PositionDescent<T>::chains() noexcept {
  for (std::size_t k = 0; k < w_.targets.size(); ++k) {
    const Target<T>& t = w_.targets[k];
    std::uint32_t within = 0;
    for (std::size_t i = 0; i < n_; ++i) within += rel_.cover[i * rel_.max_targets + k] <= T(0) ? 1u : 0u;
    if (within >= t.required) continue;
    for (std::size_t i = 0; i < n_; ++i) {
      const Reach<T> ri = reach_of(w_, f_, p_, i);
      const Point<T> qi = ri.clip(t.pos);
      if (!(ri.budget > T(0)) || within_excess(qi, t.pos, w_.robots[i].sensing) > T(0)) continue;
      for (std::size_t l = 0; l < w_.targets.size(); ++l) {
        if (l == k || rel_.cover[i * rel_.max_targets + l] > T(0)) continue;  // i does not hold target l
        const Target<T>& u = w_.targets[l];
        for (std::size_t j = 0; j < n_; ++j) {
          if (j == i) continue;
          const Reach<T> rj = reach_of(w_, f_, p_, j);
          if (!(rj.budget > T(0))) continue;
          if (!attempt2(i, qi, j, rj.clip(u.pos))) return false;
        }
      }
    }
  }
  return true;
}

template <typename T>
bool PositionDescent<T>::pairs() noexcept {
  for (std::size_t i = 0; i < n_; ++i) {
    const Reach<T> ri = reach_of(w_, f_, p_, i);
    if (!(ri.budget > T(0))) continue;
    for (std::size_t j = i + 1; j < n_; ++j) {
      const Reach<T> rj = reach_of(w_, f_, p_, j);
      if (!(rj.budget > T(0))) continue;
      T step = min_of(ri.budget, rj.budget) * T(0.5);
      for (int s = 0; s < kPairSteps; ++s, step *= T(0.5)) {
        for (int d = 0; d < 4; ++d) {
          const T dx = step * static_cast<T>(kDirX[d]), dy = step * static_cast<T>(kDirY[d]);
          const Point<T> qi = ri.clip(Point<T>{at_[i].x + dx, at_[i].y + dy});
          const Point<T> qj = rj.clip(Point<T>{at_[j].x - dx, at_[j].y - dy});
          if (!attempt2(i, qi, j, qj)) return false;
        }
      }
    }
  }
  return true;
}

template <typename T>
template <typename Body>
bool PositionDescent<T>::block(std::size_t b, int level, Body&& body) noexcept {
  BlockMemo* memo = rel_.blocks == nullptr ? nullptr : rel_.blocks + b;
  if (memo != nullptr && memo->valid && memo->accepted == accepted_ && memo->level == level) {
    // Every move scored again and rejected: the budget ends the block where it would.
    if (evaluations_ + memo->scored >= end()) {
      evaluations_ = end();
      return false;
    }
    evaluations_ += memo->scored;
    return true;
  }
  const std::uint32_t accepted = accepted_, evaluations = evaluations_;
  const bool go = body();
  if (memo != nullptr) {
    memo->valid = go && accepted_ == accepted;
    memo->accepted = accepted;
    memo->scored = evaluations_ - evaluations;
    memo->level = static_cast<std::int8_t>(level);
  }
  return go;
}

template <typename T>
void PositionDescent<T>::run(Descent descent) noexcept {
  const bool staged = descent == Descent::Staged;
  int level[kMaxRobots] = {};  // Staged: each robot's compass step is its budget / 2^level
  if (rel_.blocks != nullptr) {
    for (std::size_t b = 0; b < 2 * n_ + 2; ++b) rel_.blocks[b].valid = false;
  }
  bool improved = true;
  while (improved) {
    improved = false;
    bool level_moved = false;
    const PositionScore<T> before = best_;
    for (std::size_t i = 0; i < n_; ++i) {
      if (!single_moves(i, staged, level, &level_moved)) return;
    }
    if (staged && (better(best_, before) || level_moved)) {  // single moves first
      improved = true;
      continue;
    }
    const PositionScore<T> before_chains = best_;
    if (!block(2 * n_, -1, [&] { return chains(); })) return;
    if (staged && better(best_, before_chains)) {
      improved = true;
      continue;
    }
    if (!block(2 * n_ + 1, -1, [&] { return pairs(); })) return;
    improved = better(best_, before);
  }
}

}  // namespace

template <typename T>
PositionScore<T> improve_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p,
                                   Span<Point<T>> at, std::uint32_t max_evaluations, const RelationView<T>& rel,
                                   Descent descent, std::uint32_t* scorings, std::uint32_t stall) noexcept {
  const std::size_t n = min_of(at.size(), w.robots.size());
  const PositionScore<T> start = score_positions(w, f, Span<const Point<T>>(at.data(), n), rel);
  if (start.weighted == kUnscored) return start;
  PositionDescent<T> d(w, f, p, at, max_evaluations, rel, start, stall);
  d.run(descent);
  if (scorings != nullptr) *scorings += d.evaluations();
  return d.best();
}

template <typename T>
PositionScore<T> restart_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p,
                                   Span<Point<T>> at, PositionScore<T> score, std::uint32_t restarts,
                                   std::uint32_t max_evaluations, std::uint32_t seed, const RelationView<T>& rel,
                                   std::uint32_t budget, std::uint32_t* scorings, std::uint32_t stall) noexcept {
  const std::size_t n = min_of(at.size(), w.robots.size());
  if (n == 0 || n > kMaxRobots || score.weighted == kUnscored) return score;
  std::uint32_t spent = 0;
  std::uint32_t state = seed;
  const auto draw = [&state]() noexcept {  // the high 24 bits of a 32-bit LCG (Numerical Recipes)
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  for (std::uint32_t k = 0; k < restarts && budget - spent >= 2; ++k) {
    const std::uint32_t allowance = min_of(max_evaluations, budget - spent);
    Point<T> trial[kMaxRobots];
    for (std::size_t i = 0; i < n; ++i) trial[i] = at[i];
    const std::size_t i = draw() % n;
    const Reach<T> r = reach_of(w, f, p, i);
    const T u = static_cast<T>(draw() & 0xFFFFu) / T(65535), v = static_cast<T>(draw() & 0xFFFFu) / T(65535);
    const Point<T> q = r.clip(Point<T>{r.x0 + u * (r.x1 - r.x0), r.y0 + v * (r.y1 - r.y0)});
    if (clear_of_obstacles(w, q)) trial[i] = q;
    const PositionScore<T> s =
        improve_positions(w, f, p, Span<Point<T>>(trial, n), allowance, rel, Descent::Staged, &spent, stall);
    if (s.weighted != kUnscored && better(s, score)) {
      score = s;
      for (std::size_t j = 0; j < n; ++j) at[j] = trial[j];
    }
  }
  if (scorings != nullptr) *scorings += spent;
  return score;
}

template PositionScore<float> score_positions(const WorldView<float>&, const Formulation&, Span<const Point<float>>,
                                              const RelationView<float>&) noexcept;
template PositionScore<double> score_positions(const WorldView<double>&, const Formulation&, Span<const Point<double>>,
                                               const RelationView<double>&) noexcept;
template bool weighs_less(const WorldView<float>&, const Formulation&, Span<const Point<float>>, const RelationView<float>&,
                          std::int64_t) noexcept;
template bool weighs_less(const WorldView<double>&, const Formulation&, Span<const Point<double>>,
                          const RelationView<double>&, std::int64_t) noexcept;
template PositionScore<float> improve_positions(const WorldView<float>&, const Formulation&, const milp::ProblemView<float>&,
                                                Span<Point<float>>, std::uint32_t, const RelationView<float>&,
                                                Descent, std::uint32_t*, std::uint32_t) noexcept;
template PositionScore<double> improve_positions(const WorldView<double>&, const Formulation&,
                                                 const milp::ProblemView<double>&, Span<Point<double>>, std::uint32_t,
                                                 const RelationView<double>&, Descent, std::uint32_t*, std::uint32_t) noexcept;
template PositionScore<float> restart_positions(const WorldView<float>&, const Formulation&, const milp::ProblemView<float>&,
                                                Span<Point<float>>, PositionScore<float>, std::uint32_t, std::uint32_t,
                                                std::uint32_t, const RelationView<float>&, std::uint32_t, std::uint32_t*, std::uint32_t) noexcept;
template PositionScore<double> restart_positions(const WorldView<double>&, const Formulation&,
                                                 const milp::ProblemView<double>&, Span<Point<double>>, PositionScore<double>,
                                                 std::uint32_t, std::uint32_t, std::uint32_t, const RelationView<double>&,
                                                 std::uint32_t, std::uint32_t*, std::uint32_t) noexcept;
template void clip_positions(const WorldView<float>&, const Formulation&, const milp::ProblemView<float>&,
                             Span<Point<float>>) noexcept;
template void clip_positions(const WorldView<double>&, const Formulation&, const milp::ProblemView<double>&,
                             Span<Point<double>>) noexcept;
template void feasible_positions(const WorldView<float>&, const Formulation&, const milp::ProblemView<float>&,
                                 const float*, Span<Point<float>>) noexcept;
template void feasible_positions(const WorldView<double>&, const Formulation&, const milp::ProblemView<double>&,
                                 const double*, Span<Point<double>>) noexcept;

}  // namespace eta::model
