#include "eta/model/linearize.hpp"

#include "eta/detail/numeric.hpp"

namespace eta::model {
namespace {

using milp::Entry;
using milp::Index;
using milp::kNoIndex;

// Deterministic compile-time trigonometry (no libm: the same bits on every target).
constexpr double kPi = 3.14159265358979323846;
constexpr double cos_series(double x) {  // |x| <= pi
  double term = 1, sum = 1;
  for (int k = 1; k < 30; ++k) {
    term *= -x * x / ((2.0 * k - 1) * (2.0 * k));
    sum += term;
  }
  return sum;
}
constexpr double reduce(double x) {  // to [-pi, pi]
  while (x > kPi) x -= 2 * kPi;
  while (x < -kPi) x += 2 * kPi;
  return x;
}
constexpr double cos_c(double x) { return cos_series(reduce(x)); }
constexpr double sin_c(double x) { return cos_series(reduce(x - kPi / 2)); }

constexpr PolygonTable make_polygon() {
  PolygonTable t{};
  for (std::size_t f = 0; f < kPolygonSides; ++f) {
    const double angle = (2.0 * static_cast<double>(f) + 1.0) * kPi / static_cast<double>(kPolygonSides);
    t.nx[f] = cos_c(angle);
    t.ny[f] = sin_c(angle);
  }
  t.apothem = cos_c(kPi / static_cast<double>(kPolygonSides));
  return t;
}
constexpr PolygonTable kPolygon = make_polygon();

/// Range of one coordinate of a point term.
template <typename T>
struct Range {
  T lo, hi;
};
template <typename T>
Range<T> range_x(const milp::ProblemView<T>& p, const PointTerm<T>& a) noexcept {
  if (a.x == kNoIndex) return {a.constant.x, a.constant.x};
  return {p.col_lb(a.x), p.col_ub(a.x)};
}
template <typename T>
Range<T> range_y(const milp::ProblemView<T>& p, const PointTerm<T>& a) noexcept {
  if (a.y == kNoIndex) return {a.constant.y, a.constant.y};
  return {p.col_lb(a.y), p.col_ub(a.y)};
}
/// Ranges of a - b per axis (a and b independent).
template <typename T>
void difference_ranges(const milp::ProblemView<T>& p, const PointTerm<T>& a, const PointTerm<T>& b, Range<T>* dx,
                       Range<T>* dy) noexcept {
  const Range<T> ax = range_x(p, a), ay = range_y(p, a), bx = range_x(p, b), by = range_y(p, b);
  *dx = Range<T>{ax.lo - bx.hi, ax.hi - bx.lo};
  *dy = Range<T>{ay.lo - by.hi, ay.hi - by.lo};
}

/// Accumulates c * coordinate of a (a column entry, or a constant moved to the right-hand side).
template <typename T>
struct RowBuilder {
  Entry<T> e[5]{};
  std::size_t n = 0;
  T constant = 0;  ///< value of the constant part of the left-hand side
  void add(Index col, T coeff, T value_if_constant) noexcept {
    if (coeff == T(0)) return;
    if (col == kNoIndex) {
      constant += coeff * value_if_constant;
      return;
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (e[k].col == col) {
        e[k].value += coeff;
        return;
      }
    }
    e[n++] = Entry<T>{col, coeff};
  }
  Span<const Entry<T>> span() const noexcept { return Span<const Entry<T>>(e, n); }
};

/// Range of c_x dx + c_y dy over the box of d = a - b (a, b independent).
template <typename T>
Range<T> linear_range(T cx, T cy, Range<T> dx, Range<T> dy) noexcept {
  const T x0 = cx * dx.lo, x1 = cx * dx.hi, y0 = cy * dy.lo, y1 = cy * dy.hi;
  return {detail::min_of(x0, x1) + detail::min_of(y0, y1), detail::max_of(x0, x1) + detail::max_of(y0, y1)};
}

/// Safety margin [m] against the solver's feasibility tolerance: a relation the MILP claims
/// holds by this much, so that it stays true when the LP solution is a tolerance off.
template <typename T>
constexpr T margin() noexcept {
  return sizeof(T) >= 8 ? T(1e-5) : T(1e-3);
}

/// Margin [m] of the pairwise relations (sensing a target, a link, discs apart): a plan's
/// positions travel as directives and intentions in 1/128 m fixed point (error up to 5.5 mm),
/// and what the MILP claims must still hold for the receiver.
template <typename T>
constexpr T kRelationMargin = T(0.01);

/// Clearance [m] kept from obstacles: larger than the fixed-point rounding of positions and
/// obstacles shared over the radio (1/128 m), so a robot never finds itself inside a neighbour's
/// copy of an obstacle it planned around.
template <typename T>
constexpr T kObstacleClearance = T(0.02);

/// What an encoding returns when the builder refused a column or row (its status says why).
constexpr Encoded kRefused{Decided::Refused};

/// Counts a row the builder accepted. @return false when it refused (its status says why).
bool counted(Index row, Encoded& out) noexcept {
  if (row == kNoIndex) return false;
  ++out.rows;
  return true;
}

}  // namespace

const PolygonTable& polygon() noexcept { return kPolygon; }

template <typename T>
Encoded encode_within(milp::ProblemView<T>& p, const PointTerm<T>& a, const PointTerm<T>& b, T r_true) noexcept {
  const T r = r_true - kRelationMargin<T>;
  if (!(r > T(0))) return Encoded{Decided::AlwaysFalse};
  Range<T> dx, dy;
  difference_ranges(p, a, b, &dx, &dy);
  const T h = static_cast<T>(kPolygon.apothem) * r;
  // Separating axes of the difference box and the polygon: the polygon's facet normals and the
  // two coordinate axes (the polygon's extent along them is at most r).
  if (dx.lo > r || dx.hi < -r || dy.lo > r || dy.hi < -r) return Encoded{Decided::AlwaysFalse};
  bool all_redundant = true;
  for (std::size_t f = 0; f < kPolygonSides; ++f) {
    const Range<T> s = linear_range(static_cast<T>(kPolygon.nx[f]), static_cast<T>(kPolygon.ny[f]), dx, dy);
    if (s.lo > h) return Encoded{Decided::AlwaysFalse};
    if (s.hi > h) all_redundant = false;
  }
  if (all_redundant) return Encoded{Decided::AlwaysTrue};
  Encoded out{Decided::Open};
  out.binary = p.add_col(0, 1, 0, milp::ColType::Binary);
  if (out.binary == kNoIndex) return kRefused;
  out.binaries = 1;
  for (std::size_t f = 0; f < kPolygonSides; ++f) {
    const T nx = static_cast<T>(kPolygon.nx[f]), ny = static_cast<T>(kPolygon.ny[f]);
    const T big_m = linear_range(nx, ny, dx, dy).hi - h;
    if (!(big_m > T(0))) continue;  // redundant facet
    // n.(a - b) <= h + M (1 - z)   <=>   n.a - n.b + M z <= h + M
    RowBuilder<T> row;
    row.add(a.x, nx, a.constant.x);
    row.add(a.y, ny, a.constant.y);
    row.add(b.x, -nx, b.constant.x);
    row.add(b.y, -ny, b.constant.y);
    row.add(out.binary, big_m, 0);
    if (!counted(p.add_row(row.span(), -milp::infinity<T>(), h + big_m - row.constant), out)) return kRefused;
  }
  return out;
}

template <typename T>
Encoded encode_apart(milp::ProblemView<T>& p, const PointTerm<T>& a, const PointTerm<T>& b, T dist_true) noexcept {
  const T dist = dist_true + kRelationMargin<T>;
  Range<T> dx, dy;
  difference_ranges(p, a, b, &dx, &dy);
  // Directions: a.x - b.x >= R, b.x - a.x >= R, a.y - b.y >= R, b.y - a.y >= R.
  const Range<T> diff[4] = {dx, {-dx.hi, -dx.lo}, dy, {-dy.hi, -dy.lo}};
  bool possible[4];
  int count = 0;
  for (int d = 0; d < 4; ++d) {
    if (diff[d].lo >= dist) return Encoded{Decided::AlwaysTrue};
    possible[d] = diff[d].hi >= dist;
    count += possible[d] ? 1 : 0;
  }
  if (count == 0) return Encoded{Decided::AlwaysFalse};
  Encoded out{Decided::Open};
  out.binary = p.add_col(0, 1, 0, milp::ColType::Binary);
  if (out.binary == kNoIndex) return kRefused;
  out.binaries = 1;
  RowBuilder<T> link;  // g - sum s_d <= 0
  link.add(out.binary, 1, 0);
  for (int d = 0; d < 4; ++d) {
    if (!possible[d]) continue;
    const Index s = p.add_col(0, 1, 0, milp::ColType::Binary);
    if (s == kNoIndex) return kRefused;
    ++out.binaries;
    link.add(s, -1, 0);
    // diff_d >= R - M (1 - s), M = R - min diff_d   <=>   diff_d - M s >= R - M
    const T big_m = dist - diff[d].lo;
    const T sx = d == 0 ? T(1) : (d == 1 ? T(-1) : T(0));
    const T sy = d == 2 ? T(1) : (d == 3 ? T(-1) : T(0));
    RowBuilder<T> row;
    row.add(a.x, sx, a.constant.x);
    row.add(b.x, -sx, b.constant.x);
    row.add(a.y, sy, a.constant.y);
    row.add(b.y, -sy, b.constant.y);
    row.add(s, -big_m, 0);
    if (!counted(p.add_row(row.span(), dist - big_m - row.constant, milp::infinity<T>()), out)) return kRefused;
  }
  if (!counted(p.add_row(link.span(), -milp::infinity<T>(), 0), out)) return kRefused;
  return out;
}

template <typename T>
Encoded encode_outside(milp::ProblemView<T>& p, const PointTerm<T>& a, const Rect<T>& rect_true, bool require) noexcept {
  const Range<T> ax = range_x(p, a), ay = range_y(p, a);
  const Rect<T> rect = outside_region(rect_true, require);
  // Sides: x <= lo.x, x >= hi.x, y <= lo.y, y >= hi.y.
  const bool always[4] = {ax.hi <= rect.lo.x, ax.lo >= rect.hi.x, ay.hi <= rect.lo.y, ay.lo >= rect.hi.y};
  const bool possible[4] = {ax.lo <= rect.lo.x, ax.hi >= rect.hi.x, ay.lo <= rect.lo.y, ay.hi >= rect.hi.y};
  int count = 0;
  int only = -1;
  for (int s = 0; s < 4; ++s) {
    if (always[s]) return Encoded{Decided::AlwaysTrue};
    if (possible[s]) {
      ++count;
      only = s;
    }
  }
  if (count == 0) return Encoded{Decided::AlwaysFalse};
  const auto side_row = [&](int s, Index ind, Encoded& out) -> bool {
    // side s holds, or ind = 0:  e.g. x <= lo.x + M (1 - ind), M = ub_x - lo.x
    const bool on_x = s < 2;
    const Index col = on_x ? a.x : a.y;
    const T cst = on_x ? a.constant.x : a.constant.y;
    const Range<T> rg = on_x ? ax : ay;
    const T edge = s == 0 ? rect.lo.x : (s == 1 ? rect.hi.x : (s == 2 ? rect.lo.y : rect.hi.y));
    const bool upper = s == 0 || s == 2;  // coordinate <= edge
    RowBuilder<T> row;
    row.add(col, 1, cst);
    const T inf = milp::infinity<T>();
    if (ind == kNoIndex) {  // hard, single side: a bound in row form
      return counted(upper ? p.add_row(row.span(), -inf, edge - row.constant)
                           : p.add_row(row.span(), edge - row.constant, inf),
                     out);
    }
    if (upper) {
      const T big_m = rg.hi - edge;  // x + M ind <= edge + M
      row.add(ind, big_m, 0);
      return counted(p.add_row(row.span(), -inf, edge + big_m - row.constant), out);
    }
    const T big_m = edge - rg.lo;  // x - M ind >= edge - M
    row.add(ind, -big_m, 0);
    return counted(p.add_row(row.span(), edge - big_m - row.constant, inf), out);
  };
  Encoded out{require ? Decided::AlwaysTrue : Decided::Open};
  if (require && count == 1) {
    if (!side_row(only, kNoIndex, out)) return kRefused;
    return out;
  }
  RowBuilder<T> sum;  // require: sum s >= 1;  indicator: o - sum s <= 0
  if (!require) {
    out.binary = p.add_col(0, 1, 0, milp::ColType::Binary);
    if (out.binary == kNoIndex) return kRefused;
    out.binaries = 1;
    sum.add(out.binary, 1, 0);
  }
  for (int s = 0; s < 4; ++s) {
    if (!possible[s]) continue;
    const Index ind = p.add_col(0, 1, 0, milp::ColType::Binary);
    if (ind == kNoIndex) return kRefused;
    ++out.binaries;
    sum.add(ind, require ? T(1) : T(-1), 0);
    if (!side_row(s, ind, out)) return kRefused;
  }
  const Index row = require ? p.add_row(sum.span(), 1, milp::infinity<T>()) : p.add_row(sum.span(), -milp::infinity<T>(), 0);
  if (!counted(row, out)) return kRefused;
  return out;
}

template <typename T>
Encoded encode_inside(milp::ProblemView<T>& p, const PointTerm<T>& a, const Rect<T>& rect_true) noexcept {
  const Range<T> ax = range_x(p, a), ay = range_y(p, a);
  const Rect<T> rect = inside_region(rect_true);
  if (!(rect.lo.x <= rect.hi.x && rect.lo.y <= rect.hi.y)) return Encoded{Decided::AlwaysFalse};
  if (ax.hi < rect.lo.x || ax.lo > rect.hi.x || ay.hi < rect.lo.y || ay.lo > rect.hi.y) return Encoded{Decided::AlwaysFalse};
  // Sides: x >= lo.x, x <= hi.x, y >= lo.y, y <= hi.y; one the bounds imply gets no row.
  const bool needed[4] = {ax.lo < rect.lo.x, ax.hi > rect.hi.x, ay.lo < rect.lo.y, ay.hi > rect.hi.y};
  if (!needed[0] && !needed[1] && !needed[2] && !needed[3]) return Encoded{Decided::AlwaysTrue};
  Encoded out{Decided::Open};
  out.binary = p.add_col(0, 1, 0, milp::ColType::Binary);
  if (out.binary == kNoIndex) return kRefused;
  out.binaries = 1;
  const T inf = milp::infinity<T>();
  for (int s = 0; s < 4; ++s) {
    if (!needed[s]) continue;
    const bool on_x = s < 2;
    RowBuilder<T> row;
    row.add(on_x ? a.x : a.y, 1, on_x ? a.constant.x : a.constant.y);
    const Range<T> rg = on_x ? ax : ay;
    Index r = kNoIndex;
    if (s == 0 || s == 2) {  // x >= lo - M (1 - z):  x - M z >= lo - M, M = lo - lb
      const T edge = s == 0 ? rect.lo.x : rect.lo.y, big_m = edge - rg.lo;
      row.add(out.binary, -big_m, 0);
      r = p.add_row(row.span(), edge - big_m - row.constant, inf);
    } else {  // x <= hi + M (1 - z):  x + M z <= hi + M, M = ub - hi
      const T edge = s == 1 ? rect.hi.x : rect.hi.y, big_m = rg.hi - edge;
      row.add(out.binary, big_m, 0);
      r = p.add_row(row.span(), -inf, edge + big_m - row.constant);
    }
    if (!counted(r, out)) return kRefused;
  }
  return out;
}

template <typename T>
Rect<T> inside_region(const Rect<T>& r) noexcept {
  const T m = kRelationMargin<T>;
  return Rect<T>{{r.lo.x + m, r.lo.y + m}, {r.hi.x - m, r.hi.y - m}};
}

template <typename T>
T inside_excess(const Point<T>& a, const Rect<T>& rect) noexcept {
  const Rect<T> r = inside_region(rect);
  return detail::max_of(detail::max_of(r.lo.x - a.x, a.x - r.hi.x), detail::max_of(r.lo.y - a.y, a.y - r.hi.y));
}

/// True when the polygon's normals in T are (+-c, +-s) and (+-s, +-c) for c = nx[0], s = ny[0]
/// (the octagon in float: the double table's last bits differ by facet). Then the largest n . d
/// over the facets is c |dx| + s |dy| or s |dx| + c |dy|, with the same rounding as the facet loop
/// (a product's rounding is symmetric in sign, and a sum's is monotone).
template <typename T>
constexpr bool symmetric_octagon() noexcept {
  if (kPolygonSides != 8) return false;
  const T c = static_cast<T>(kPolygon.nx[0]), s = static_cast<T>(kPolygon.ny[0]);
  if (!(c > T(0) && s > T(0))) return false;
  const T want_x[8] = {c, s, -s, -c, -c, -s, s, c};
  const T want_y[8] = {s, c, c, s, -s, -c, -c, -s};
  for (std::size_t f = 0; f < 8 && f < kPolygonSides; ++f) {
    if (static_cast<T>(kPolygon.nx[f]) != want_x[f] || static_cast<T>(kPolygon.ny[f]) != want_y[f]) return false;
  }
  return true;
}

template <typename T>
T within_excess(const Point<T>& a, const Point<T>& b, T r_true) noexcept {
  const T r = r_true - kRelationMargin<T>;
  if (!(r > T(0))) return milp::infinity<T>();
  const T h = static_cast<T>(kPolygon.apothem) * r;
  const T dx = a.x - b.x, dy = a.y - b.y;
  if constexpr (symmetric_octagon<T>()) {
    constexpr T c = static_cast<T>(kPolygon.nx[0]), s = static_cast<T>(kPolygon.ny[0]);
    const T ax = detail::abs_of(dx), ay = detail::abs_of(dy);
    return detail::max_of(c * ax + s * ay, s * ax + c * ay) - h;
  }
  T most = -milp::infinity<T>();
  for (std::size_t f = 0; f < kPolygonSides; ++f) {
    most = detail::max_of(most, static_cast<T>(kPolygon.nx[f]) * dx + static_cast<T>(kPolygon.ny[f]) * dy);
  }
  return most - h;
}

template <typename T>
T apart_shortfall(const Point<T>& a, const Point<T>& b, T dist_true) noexcept {
  const T dist = dist_true + kRelationMargin<T>;
  return dist - detail::max_of(detail::abs_of(a.x - b.x), detail::abs_of(a.y - b.y));
}

template <typename T>
Rect<T> outside_region(const Rect<T>& r, bool require) noexcept {
  const T m = require ? kObstacleClearance<T> : margin<T>();
  return Rect<T>{{r.lo.x - m, r.lo.y - m}, {r.hi.x + m, r.hi.y + m}};
}

template <typename T>
T outside_depth(const Point<T>& a, const Rect<T>& rect, bool require) noexcept {
  const Rect<T> r = outside_region(rect, require);
  return detail::min_of(detail::min_of(a.x - r.lo.x, r.hi.x - a.x), detail::min_of(a.y - r.lo.y, r.hi.y - a.y));
}

template Encoded encode_inside(milp::ProblemView<float>&, const PointTerm<float>&, const Rect<float>&) noexcept;
template Encoded encode_inside(milp::ProblemView<double>&, const PointTerm<double>&, const Rect<double>&) noexcept;
template Rect<float> inside_region(const Rect<float>&) noexcept;
template Rect<double> inside_region(const Rect<double>&) noexcept;
template float inside_excess(const Point<float>&, const Rect<float>&) noexcept;
template double inside_excess(const Point<double>&, const Rect<double>&) noexcept;
template float within_excess(const Point<float>&, const Point<float>&, float) noexcept;
template double within_excess(const Point<double>&, const Point<double>&, double) noexcept;
template float apart_shortfall(const Point<float>&, const Point<float>&, float) noexcept;
template double apart_shortfall(const Point<double>&, const Point<double>&, double) noexcept;
template Rect<float> outside_region(const Rect<float>&, bool) noexcept;
template Rect<double> outside_region(const Rect<double>&, bool) noexcept;
template float outside_depth(const Point<float>&, const Rect<float>&, bool) noexcept;
template double outside_depth(const Point<double>&, const Rect<double>&, bool) noexcept;

template Encoded encode_within(milp::ProblemView<float>&, const PointTerm<float>&, const PointTerm<float>&, float) noexcept;
template Encoded encode_within(milp::ProblemView<double>&, const PointTerm<double>&, const PointTerm<double>&,
                               double) noexcept;
template Encoded encode_apart(milp::ProblemView<float>&, const PointTerm<float>&, const PointTerm<float>&, float) noexcept;
template Encoded encode_apart(milp::ProblemView<double>&, const PointTerm<double>&, const PointTerm<double>&,
                              double) noexcept;
template Encoded encode_outside(milp::ProblemView<float>&, const PointTerm<float>&, const Rect<float>&, bool) noexcept;
template Encoded encode_outside(milp::ProblemView<double>&, const PointTerm<double>&, const Rect<double>&,
                                bool) noexcept;

}  // namespace eta::model
