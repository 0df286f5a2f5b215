// Conservative linear encodings of the geometric relations the task-allocation MILP needs, each
// with the presolve that fixes what the variables' bounds already decide (spec section 2):
//   within(a, b, r):   binary z, z = 1 => a - b inside the regular kPolygonSides-gon inscribed in
//                      the disc of radius r (so |a - b| <= r truly). Facet rows that the bounds
//                      make redundant are not added; big-M values are the tightest the bounds give.
//   apart(a, b, R):    binary g, g = 1 => |a - b|_inf >= R (so |a - b| >= R), one binary per
//                      direction that the bounds allow.
//   outside(a, rect):  binary o, o = 1 => a outside the open rectangle (on a side or beyond),
//                      one binary per side that the bounds allow; `require` makes it a hard
//                      constraint (obstacles) instead of a 0/1 indicator (explored rectangles).
// A point is a pair of columns (x, y) whose bounds are read from the problem, or a constant.
// Every encoding keeps a safety margin against the solver's feasibility tolerance and the wire's
// fixed-point rounding of positions (1/128 m): r is shrunk and R grown by 1 cm, explored
// rectangles grown by 1e-5 m (double) / 1e-3 m (float), obstacles kept at a 2 cm clearance.
#pragma once
#include <cstdint>

#include "eta/milp/model.hpp"
#include "eta/model/world.hpp"

namespace eta::model {

/// A point of the MILP: columns x and y, or a constant when x == y == kNoIndex.
template <typename T>
struct PointTerm {
  milp::Index x = milp::kNoIndex;
  milp::Index y = milp::kNoIndex;
  Point<T> constant{};  ///< used when x == y == kNoIndex
};

enum class Decided : std::uint8_t {
  Open,         ///< a binary decides it (Encoded::binary)
  AlwaysTrue,   ///< holds for every value the bounds allow: no binary, no row
  AlwaysFalse,  ///< can never hold: no binary, no row
  Refused,      ///< the builder refused a column or row (its build status says why): no verdict
};

struct Encoded {
  Decided decided = Decided::AlwaysFalse;
  milp::Index binary = milp::kNoIndex;  ///< the indicator column when decided == Open
  std::uint16_t binaries = 0;           ///< binary columns added (indicator included)
  std::uint16_t rows = 0;               ///< rows added
};

/// The most one encoding adds to a problem, whatever the bounds decide (formulation_size() sums
/// them). within: the indicator and a row per polygon facet (x, y of a point and of a constant or
/// a second point, the indicator); apart: the indicator, a binary and a row (two x or two y and
/// the binary) per direction, the link row; outside: a binary and a row (coordinate, binary) per
/// side and the sum row, plus the indicator unless `require`.
constexpr milp::ProblemSize within_size(bool two_points) noexcept {
  return {kPolygonSides, 1, kPolygonSides * (two_points ? 5 : 3)};
}
inline constexpr milp::ProblemSize kApartSize{5, 5, 4 * 3 + 5};
/// inside: the indicator and a row (coordinate, indicator) per side.
inline constexpr milp::ProblemSize kInsideSize{4, 1, 4 * 2};
constexpr milp::ProblemSize outside_size(bool require) noexcept {
  return require ? milp::ProblemSize{5, 4, 4 * 2 + 4} : milp::ProblemSize{5, 5, 4 * 2 + 5};
}

/// The regular polygon used for "within r": vertex f at angle 2 pi f / N; facet f has the unit
/// normal at angle (2f + 1) pi / N and lies at distance r cos(pi / N) from the centre.
struct PolygonTable {
  double nx[kPolygonSides];
  double ny[kPolygonSides];
  double apothem;  ///< cos(pi / N)
};
const PolygonTable& polygon() noexcept;

/// See the file comment. On builder failure the problem's build status says why and the result
/// is Refused (never a decided relation). @pre r > 0, R > 0; every column named has finite bounds.
template <typename T>
Encoded encode_within(milp::ProblemView<T>& p, const PointTerm<T>& a, const PointTerm<T>& b, T r) noexcept;
template <typename T>
Encoded encode_apart(milp::ProblemView<T>& p, const PointTerm<T>& a, const PointTerm<T>& b, T dist) noexcept;
template <typename T>
Encoded encode_outside(milp::ProblemView<T>& p, const PointTerm<T>& a, const Rect<T>& rect, bool require) noexcept;
/// "a ends in rect" as an indicator (a frontier's square): one binary and a big-M row per side the
/// bounds do not already imply; the square shrunk by the relation margin, so the claim holds for
/// the receiver of a plan.
template <typename T>
Encoded encode_inside(milp::ProblemView<T>& p, const PointTerm<T>& a, const Rect<T>& rect) noexcept;

/// The same relations on fixed points, with the same polygon and margins as the encodings (a
/// relation holds exactly when its value is <= 0; the value says by how far it misses) [m]:
/// within: how far a - b lies outside the polygon of within(r) (+inf when r leaves no polygon);
/// apart: how much |a - b|_inf falls short of apart(R)'s distance;
/// outside: how deep a lies inside rect grown as outside(rect, require) grows it.
template <typename T>
T within_excess(const Point<T>& a, const Point<T>& b, T r) noexcept;
template <typename T>
T apart_shortfall(const Point<T>& a, const Point<T>& b, T dist) noexcept;
template <typename T>
T outside_depth(const Point<T>& a, const Rect<T>& rect, bool require) noexcept;
/// inside: how far (L-infinity) a lies outside rect shrunk as inside(rect) shrinks it.
template <typename T>
T inside_excess(const Point<T>& a, const Rect<T>& rect) noexcept;
/// The rectangle inside(rect) keeps a point in (rect shrunk by the relation margin).
template <typename T>
Rect<T> inside_region(const Rect<T>& rect) noexcept;
/// The rectangle outside(rect, require) keeps a point out of (rect grown by its margin).
template <typename T>
Rect<T> outside_region(const Rect<T>& rect, bool require) noexcept;

}  // namespace eta::model
