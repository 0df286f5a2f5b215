#include "eta/model/position_search.hpp"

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
/// Compass directions of L1 length 1.
constexpr double kDirX[8] = {1, -1, 0, 0, 0.5, -0.5, 0.5, -0.5};
constexpr double kDirY[8] = {0, 0, 1, -1, 0.5, 0.5, -0.5, -0.5};

template <typename T>
bool better(const PositionScore<T>& a, const PositionScore<T>& b) noexcept {
  if (a.weighted != b.weighted) return a.weighted > b.weighted;
  return a.shortfall < b.shortfall * (T(1) - T(1e-6)) - T(1e-9);
}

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

template <typename T>
PositionScore<T> score_positions(const WorldView<T>& w, const Formulation& f, Span<const Point<T>> at) noexcept {
  const std::size_t n = min_of(at.size(), min_of(w.robots.size(), kMaxRobots));
  const Weights& wt = f.weights;
  const T alpha = static_cast<T>(wt.alpha), beta = static_cast<T>(wt.beta), gamma = static_cast<T>(wt.gamma),
          delta = static_cast<T>(wt.delta);
  std::int64_t covered = 0, connected = 0, apart = 0, outside = 0;
  T shortfall = 0;
  // T: robots within each target's polygon; a miss costs the smallest excesses still needed.
  for (const Target<T>& t : w.targets) {
    std::uint32_t within = 0;
    T miss[kMaxRobots];
    std::size_t nmiss = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const T e = within_excess(at[i], t.pos, w.robots[i].sensing);
      if (e <= T(0)) {
        ++within;
      } else if (e < milp::infinity<T>()) {
        std::size_t k = nmiss++;  // insertion: ascending
        while (k > 0 && miss[k - 1] > e) {
          miss[k] = miss[k - 1];
          --k;
        }
        miss[k] = e;
      }
    }
    if (within >= t.required) {
      ++covered;
      continue;
    }
    for (std::size_t k = 0; k < nmiss && k < t.required - within; ++k) shortfall += alpha * miss[k];
  }
  // C: pairs connected through at most f.hops direct links; A: discs apart.
  bool link[kMaxRobots][kMaxRobots];
  T link_excess[kMaxRobots][kMaxRobots];
  for (std::size_t i = 0; i < n; ++i) {
    link[i][i] = false;
    for (std::size_t j = i + 1; j < n; ++j) {
      const Robot<T>& a = w.robots[i];
      const Robot<T>& b = w.robots[j];
      const T e = within_excess(at[i], at[j], min_of(a.comm, b.comm));
      link_excess[i][j] = e;
      link[i][j] = link[j][i] = e <= T(0);
      const T s = apart_shortfall(at[i], at[j], a.sensing + b.sensing);
      if (s <= T(0)) {
        ++apart;
      } else {
        shortfall += gamma * s;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    // Breadth-first from i, at most f.hops levels.
    std::uint8_t hop[kMaxRobots];
    std::uint8_t queue[kMaxRobots];
    for (std::size_t k = 0; k < n; ++k) hop[k] = 0xFF;
    std::size_t head = 0, tail = 0;
    hop[i] = 0;
    queue[tail++] = static_cast<std::uint8_t>(i);
    while (head < tail) {
      const std::size_t k = queue[head++];
      if (hop[k] >= f.hops) continue;
      for (std::size_t j = 0; j < n; ++j) {
        if (link[k][j] && hop[j] == 0xFF) {
          hop[j] = static_cast<std::uint8_t>(hop[k] + 1);
          queue[tail++] = static_cast<std::uint8_t>(j);
        }
      }
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      if (hop[j] != 0xFF) {
        ++connected;
      } else if (link_excess[i][j] < milp::infinity<T>()) {
        shortfall += beta * link_excess[i][j];
      }
    }
  }
  // E: outside each explored rectangle.
  for (std::size_t i = 0; i < n; ++i) {
    for (const Rect<T>& e : w.explored) {
      const T d = outside_depth(at[i], e, false);
      if (d <= T(0)) {
        ++outside;
      } else {
        shortfall += delta * d;
      }
    }
  }
  PositionScore<T> s;
  s.weighted = wt.alpha * covered + wt.beta * connected + wt.gamma * apart + wt.delta * outside;
  s.shortfall = shortfall;
  return s;
}

template <typename T>
void feasible_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p, const T* lp_x,
                        Span<Point<T>> at) noexcept {
  const std::size_t n = min_of(at.size(), w.robots.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Reach<T> r = reach_of(w, f, p, i);
    const Point<T> q = r.clip(Point<T>{lp_x[f.x[i]], lp_x[f.y[i]]});
    at[i] = clear_of_obstacles(w, q) ? q : r.clip(r.pos);
  }
}

template <typename T>
PositionScore<T> improve_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p,
                                   Span<Point<T>> at, std::uint32_t max_evaluations) noexcept {
  const std::size_t n = min_of(at.size(), min_of(w.robots.size(), kMaxRobots));
  const Span<const Point<T>> view(at.data(), n);
  PositionScore<T> best = score_positions(w, f, view);
  std::uint32_t evaluations = 1;
  // Tries q for robot i; keeps it when better. @return false once the budget is spent.
  auto attempt = [&](std::size_t i, const Point<T>& q) {
    if (q.x == at[i].x && q.y == at[i].y) return true;
    if (!clear_of_obstacles(w, q)) return true;
    const Point<T> old = at[i];
    at[i] = q;
    const PositionScore<T> s = score_positions(w, f, view);
    if (better(s, best)) {
      best = s;
    } else {
      at[i] = old;
    }
    return ++evaluations < max_evaluations;
  };
  auto attempt2 = [&](std::size_t i, const Point<T>& qi, std::size_t j, const Point<T>& qj) {
    if (!clear_of_obstacles(w, qi) || !clear_of_obstacles(w, qj)) return true;
    const Point<T> oi = at[i], oj = at[j];
    at[i] = qi;
    at[j] = qj;
    const PositionScore<T> s = score_positions(w, f, view);
    if (better(s, best)) {
      best = s;
    } else {
      at[i] = oi;
      at[j] = oj;
    }
    return ++evaluations < max_evaluations;
  };
  bool improved = true;
  while (improved) {
    improved = false;
    const PositionScore<T> before = best;
    for (std::size_t i = 0; i < n; ++i) {
      const Reach<T> r = reach_of(w, f, p, i);
      if (!(r.budget > T(0)) || (r.x0 >= r.x1 && r.y0 >= r.y1)) continue;
      for (const Target<T>& t : w.targets) {
        if (!attempt(i, r.clip(t.pos))) return best;
      }
      T step = r.budget;
      for (int s = 0; s < kSteps; ++s, step *= T(0.5)) {
        for (int d = 0; d < 8; ++d) {
          const Point<T> q{at[i].x + step * static_cast<T>(kDirX[d]), at[i].y + step * static_cast<T>(kDirY[d])};
          if (!attempt(i, r.clip(q))) return best;
        }
      }
    }
    // Pairs: two robots step apart (or together) along an axis at once, where one alone cannot
    // without losing a relation it holds.
    for (std::size_t i = 0; i < n; ++i) {
      const Reach<T> ri = reach_of(w, f, p, i);
      if (!(ri.budget > T(0))) continue;
      for (std::size_t j = i + 1; j < n; ++j) {
        const Reach<T> rj = reach_of(w, f, p, j);
        if (!(rj.budget > T(0))) continue;
        T step = min_of(ri.budget, rj.budget) * T(0.5);
        for (int s = 0; s < kPairSteps; ++s, step *= T(0.5)) {
          for (int d = 0; d < 4; ++d) {
            const T dx = step * static_cast<T>(kDirX[d]), dy = step * static_cast<T>(kDirY[d]);
            const Point<T> qi = ri.clip(Point<T>{at[i].x + dx, at[i].y + dy});
            const Point<T> qj = rj.clip(Point<T>{at[j].x - dx, at[j].y - dy});
            if (!attempt2(i, qi, j, qj)) return best;
          }
        }
      }
    }
    improved = better(best, before);
  }
  return best;
}

template PositionScore<float> score_positions(const WorldView<float>&, const Formulation&, Span<const Point<float>>) noexcept;
template PositionScore<double> score_positions(const WorldView<double>&, const Formulation&,
                                               Span<const Point<double>>) noexcept;
template PositionScore<float> improve_positions(const WorldView<float>&, const Formulation&, const milp::ProblemView<float>&,
                                                Span<Point<float>>, std::uint32_t) noexcept;
template PositionScore<double> improve_positions(const WorldView<double>&, const Formulation&,
                                                 const milp::ProblemView<double>&, Span<Point<double>>,
                                                 std::uint32_t) noexcept;
template void feasible_positions(const WorldView<float>&, const Formulation&, const milp::ProblemView<float>&,
                                 const float*, Span<Point<float>>) noexcept;
template void feasible_positions(const WorldView<double>&, const Formulation&, const milp::ProblemView<double>&,
                                 const double*, Span<Point<double>>) noexcept;

}  // namespace eta::model
