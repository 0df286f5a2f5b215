#include "eta/model/formulation.hpp"

#include "eta/detail/numeric.hpp"
#include "eta/model/linearize.hpp"

namespace eta::model {
namespace {

using milp::ColType;
using milp::Entry;
using milp::Index;
using milp::kNoIndex;

/// A 0/1 quantity of the connectivity encoding: a constant or a column, in 2 bytes (the
/// n x n tables of them live on the stack).
/// What a 0/1 term of the formulation is: decided false, decided true, or a column's value.
enum class TermKind : std::uint8_t { Zero, One, Column };
struct Term {
  static constexpr Index kZero = 0xFFFE, kOne = 0xFFFD;  // never column indices (< kNoIndex - 2)
  Index v = kZero;
  constexpr Term() = default;
  constexpr Term(TermKind k, Index c) : v(k == TermKind::Zero ? kZero : (k == TermKind::One ? kOne : c)) {}
  constexpr TermKind kind() const { return v == kZero ? TermKind::Zero : (v == kOne ? TermKind::One : TermKind::Column); }
  constexpr Index col() const { return v; }
};
static_assert(sizeof(Term) == 2, "compact terms");

Term from_encoding(const Encoded& e) noexcept {
  if (e.decided == Decided::AlwaysTrue) return Term{TermKind::One, kNoIndex};
  if (e.decided == Decided::AlwaysFalse || e.decided == Decided::Refused) return Term{TermKind::Zero, kNoIndex};  // refused: p says so
  return Term{TermKind::Column, e.binary};
}

template <typename T>
bool add_cost(milp::ProblemView<T>& p, Index col, T c) noexcept {
  return p.set_cost(col, p.cost(col) + c) == Status::Ok;
}

/// q <= t for a column q and a term t (t constant 1: nothing to add).
template <typename T>
void bound_by(milp::ProblemView<T>& p, Index q, const Term& t) noexcept {
  if (t.kind() != TermKind::Column) return;
  const Entry<T> row[] = {{q, T(1)}, {t.col(), T(-1)}};
  (void)p.add_row(row, -milp::infinity<T>(), T(0));
}

}  // namespace


namespace {

/// What the sections of build_formulation() share: the problem, the world, each robot's point
/// (its x, y columns), the objective's constant part and the naive binary count.
template <typename T>
struct Build {
  milp::ProblemView<T>& p;
  const WorldView<T>& w;
  std::size_t n;
  T alpha, beta, gamma, delta;
  PointTerm<T> pt[kMaxRobots];
  T offset = 0;
  std::uint32_t naive = 0;
  void add_positions() noexcept;     ///< 1.
  Status add_obstacles() noexcept;   ///< 2. InvalidArgument: a moving robot can never end outside one
  void add_targets() noexcept;       ///< 3.
  void add_apart() noexcept;         ///< 4.
  void add_explored() noexcept;      ///< 5.
  void add_frontiers() noexcept;     ///< 5b.
  Status add_connectivity(std::uint8_t max_hops, Formulation& out) noexcept;  ///< 6.
};

/// 1. Positions: box and L1 motion budget (the diamond's four rows, where not implied).
template <typename T>
void Build<T>::add_positions() noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    const Robot<T>& r = w.robots[i];
    const T b = r.speed * w.tau;
    const T x0 = detail::max_of(w.box.lo.x, r.pos.x - b), x1 = detail::min_of(w.box.hi.x, r.pos.x + b);
    const T y0 = detail::max_of(w.box.lo.y, r.pos.y - b), y1 = detail::min_of(w.box.hi.y, r.pos.y + b);
    pt[i].x = p.add_col(x0, x1, 0);
    pt[i].y = p.add_col(y0, y1, 0);
    if (pt[i].y == kNoIndex) break;
    for (int sx = -1; sx <= 1; sx += 2) {
      for (int sy = -1; sy <= 1; sy += 2) {
        const T fx = static_cast<T>(sx), fy = static_cast<T>(sy);
        const T rhs = b + fx * r.pos.x + fy * r.pos.y;
        const T most = detail::max_of(fx * x0, fx * x1) + detail::max_of(fy * y0, fy * y1);
        if (most <= rhs) continue;  // the box implies it
        const Entry<T> row[] = {{pt[i].x, fx}, {pt[i].y, fy}};
        (void)p.add_row(row, -milp::infinity<T>(), rhs);
      }
    }
  }
}

/// 2. Known obstacles: end outside each one.
template <typename T>
Status Build<T>::add_obstacles() noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    for (const Rect<T>& o : w.obstacles) {
      naive += 4;
      const Decided d = encode_outside(p, pt[i], o, true).decided;
      if (d == Decided::Refused) return Status::CapacityExceeded;  // out of rows or columns: shrink
      // A robot that cannot move (speed 0: a neighbour fixed at its intention) stands where it
      // stands; inside an obstacle's 2 cm clearance that is no verdict on the world (its position
      // is a constant of the MILP). A robot that can move but never clear the obstacle can.
      if (d == Decided::AlwaysFalse && w.robots[i].speed * w.tau > T(0)) return Status::InvalidArgument;
    }
  }
  return Status::Ok;
}

/// 3. T: target k is covered when `required` robots sense it.
template <typename T>
void Build<T>::add_targets() noexcept {
  for (const Target<T>& t : w.targets) {
    PointTerm<T> target;
    target.constant = t.pos;
    std::uint32_t always = 0;
    Entry<T> row[kMaxRobots + 1];
    std::size_t len = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ++naive;
      const Encoded e = encode_within(p, pt[i], target, w.robots[i].sensing);
      if (e.decided == Decided::AlwaysTrue) ++always;
      if (e.decided == Decided::Open) row[len++] = Entry<T>{e.binary, T(1)};
    }
    ++naive;
    if (always >= t.required) {
      offset += alpha;
      continue;
    }
    if (always + len < t.required) continue;  // cannot be covered this period
    const Index u = p.add_col(0, 1, alpha, ColType::Binary);
    if (u == kNoIndex) break;
    row[len++] = Entry<T>{u, -static_cast<T>(t.required)};
    (void)p.add_row(Span<const Entry<T>>(row, len), -static_cast<T>(always), milp::infinity<T>());
  }
}

/// 4. A: sensing discs apart.
template <typename T>
void Build<T>::add_apart() noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      naive += 5;
      const Encoded e = encode_apart(p, pt[i], pt[j], w.robots[i].sensing + w.robots[j].sensing);
      if (e.decided == Decided::AlwaysTrue) offset += gamma;
      if (e.decided == Decided::Open) (void)add_cost(p, e.binary, gamma);
    }
  }
}

/// 5. E: outside each explored rectangle.
template <typename T>
void Build<T>::add_explored() noexcept {
  for (std::size_t i = 0; i < w.explorer_count(); ++i) {
    for (const Rect<T>& e : w.explored) {
      naive += 5;
      const Encoded enc = encode_outside(p, pt[i], e, false);
      if (enc.decided == Decided::AlwaysTrue) offset += delta;
      if (enc.decided == Decided::Open) (void)add_cost(p, enc.binary, delta);
    }
  }
}

/// 5b. E, new ground: robot i ends in frontier q's square (one indicator each); a robot's squares
/// are disjoint (validate()), so its indicators sum to at most 1, a row that tightens the LP.
template <typename T>
void Build<T>::add_frontiers() noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    Entry<T> row[kFrontiersPerRobot * kMaxRobots];
    std::size_t len = 0;
    bool always = false;
    for (const Frontier<T>& f : w.frontiers) {
      if (f.robot != i) continue;
      ++naive;
      const Encoded e = encode_inside(p, pt[i], f.square());
      const T value = delta * static_cast<T>(f.value);
      if (e.decided == Decided::AlwaysTrue) {
        offset += value;
        always = true;
      }
      if (e.decided == Decided::Open) {
        (void)add_cost(p, e.binary, value);
        row[len++] = Entry<T>{e.binary, T(1)};
      }
    }
    // In one square for sure: the others are out of reach (disjoint); else at most one of them.
    if (always) {
      for (std::size_t q = 0; q < len; ++q) (void)p.set_col_bounds(row[q].col, T(0), T(0));
    } else if (len >= 2) {
      (void)p.add_row(Span<const Entry<T>>(row, len), -milp::infinity<T>(), T(1));
    }
  }
}

/// 6. C: direct links, then hop-indexed reachability. W^1 = L; W^h_ij <= W^(h-1)_ij +
template <typename T>
Status Build<T>::add_connectivity(std::uint8_t max_hops, Formulation& out) noexcept {
  // sum_k Q_ikj with Q_ikj <= L_ik, Q_ikj <= W^(h-1)_kj. Every bound is an upper bound and the
  // objective maximises, so W may be continuous: W^h_ij > 0 only if a path of <= h links exists.
  Term link[kMaxRobots][kMaxRobots];
  Term reach[kMaxRobots][kMaxRobots];
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      ++naive;
      const T c = detail::min_of(w.robots[i].comm, w.robots[j].comm);
      link[i][j] = link[j][i] = from_encoding(encode_within(p, pt[i], pt[j], c));
      reach[i][j] = reach[j][i] = link[i][j];
    }
  }
  const std::size_t hops = max_hops == 0 || max_hops >= n ? n - 1 : max_hops;
  out.hops = static_cast<std::uint8_t>(hops);
  for (std::size_t hop = 2; hop <= hops; ++hop) {
    Term next[kMaxRobots][kMaxRobots];
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        Term terms[kMaxRobots];
        std::size_t nt = 0;
        bool one = reach[i][j].kind() == TermKind::One;
        if (reach[i][j].kind() == TermKind::Column) terms[nt++] = reach[i][j];
        for (std::size_t k = 0; k < n && !one; ++k) {
          if (k == i || k == j) continue;
          const Term a = link[i][k], b = reach[k][j];
          if (a.kind() == TermKind::Zero || b.kind() == TermKind::Zero) continue;
          if (a.kind() == TermKind::One && b.kind() == TermKind::One) {
            one = true;
          } else if (a.kind() == TermKind::One || b.kind() == TermKind::One) {
            terms[nt++] = a.kind() == TermKind::One ? b : a;
          } else {
            const Index q = p.add_col(0, 1, 0, ColType::Continuous);
            if (q == kNoIndex) return Status::CapacityExceeded;
            bound_by(p, q, a);
            bound_by(p, q, b);
            terms[nt++] = Term{TermKind::Column, q};
          }
        }
        if (one) {
          next[i][j] = next[j][i] = Term{TermKind::One, kNoIndex};
        } else if (nt == 0) {
          next[i][j] = next[j][i] = Term{TermKind::Zero, kNoIndex};
        } else if (nt == 1) {
          next[i][j] = next[j][i] = terms[0];
        } else {
          const Index v = p.add_col(0, 1, 0, ColType::Continuous);
          if (v == kNoIndex) return Status::CapacityExceeded;
          Entry<T> row[kMaxRobots + 1];
          row[0] = Entry<T>{v, T(1)};
          for (std::size_t q = 0; q < nt; ++q) row[q + 1] = Entry<T>{terms[q].col(), T(-1)};
          (void)p.add_row(Span<const Entry<T>>(row, nt + 1), -milp::infinity<T>(), T(0));
          next[i][j] = next[j][i] = Term{TermKind::Column, v};
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (i != j) reach[i][j] = next[i][j];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (reach[i][j].kind() == TermKind::One) offset += beta;
      if (reach[i][j].kind() == TermKind::Column) (void)add_cost(p, reach[i][j].col(), beta);
    }
  }
  return Status::Ok;
}

}  // namespace

template <typename T>
Status build_formulation(const WorldView<T>& w, const Weights& weights_in, milp::ProblemView<T>& p,
                         Formulation& out, std::uint8_t max_hops) noexcept {
  if (validate(w) != WorldStatus::Ok) return Status::InvalidArgument;
  const std::size_t n = w.robots.size();
  if (n > kMaxRobots) return Status::CapacityExceeded;
  p.clear();
  p.set_sense(milp::Sense::Maximize);
  out = Formulation{};
  const Weights wt = resolve_weights(weights_in, n, w.explored.size(), frontier_most(w));
  out.weights = wt;
  Build<T> build{p, w, n, static_cast<T>(wt.alpha), static_cast<T>(wt.beta), static_cast<T>(wt.gamma), static_cast<T>(wt.delta), {}, 0, 0};
  build.add_positions();
  if (const Status s = build.add_obstacles(); s != Status::Ok) return s;
  build.add_targets();
  build.add_apart();
  build.add_explored();
  build.add_frontiers();
  if (const Status s = build.add_connectivity(max_hops, out); s != Status::Ok) return s;
  for (std::size_t i = 0; i < n; ++i) {
    out.x[i] = build.pt[i].x;
    out.y[i] = build.pt[i].y;
  }
  const T offset = build.offset;
  const std::uint32_t naive = build.naive;
  p.set_objective_offset(offset);
  out.stats.rows = p.rows();
  out.stats.cols = p.cols();
  out.stats.binaries_naive = static_cast<std::uint16_t>(naive);
  for (Index j = 0; j < p.cols(); ++j) {
    if (p.is_integer(j)) ++out.stats.binaries;
  }
  if (p.build_status() == Status::Ok) return Status::Ok;
  return p.build_status() == Status::CapacityExceeded ? Status::CapacityExceeded : Status::InvalidArgument;
}

template <typename T>
std::uint32_t verify_positions(const WorldView<T>& w, Span<Point<T>> positions, PathWorkspace<T>& paths) noexcept {
  std::uint32_t replaced = 0;
  for (std::size_t i = 0; i < positions.size() && i < w.robots.size(); ++i) {
    const Robot<T>& r = w.robots[i];
    if (!reachable(r.pos, positions[i], r.speed * w.tau, w.box, w.obstacles, paths)) {
      positions[i] = r.pos;
      ++replaced;
    }
  }
  return replaced;
}

template Status build_formulation(const WorldView<float>&, const Weights&, milp::ProblemView<float>&,
                                  Formulation&, std::uint8_t) noexcept;
template Status build_formulation(const WorldView<double>&, const Weights&, milp::ProblemView<double>&,
                                  Formulation&, std::uint8_t) noexcept;
template std::uint32_t verify_positions(const WorldView<float>&, Span<Point<float>>, PathWorkspace<float>&) noexcept;
template std::uint32_t verify_positions(const WorldView<double>&, Span<Point<double>>, PathWorkspace<double>&) noexcept;

}  // namespace eta::model
