#include "eta/model/frontier.hpp"

#include "eta/detail/numeric.hpp"
#include "eta/model/linearize.hpp"

namespace eta::model {
namespace {

using detail::max_of;
using detail::min_of;

template <typename T>
bool claimed_at(const Point<T>& c, Span<const Disc<T>> claimed) noexcept {
  for (const Disc<T>& d : claimed) {
    const T dx = c.x - d.centre.x, dy = c.y - d.centre.y;
    if (dx * dx + dy * dy <= d.radius * d.radius) return true;
  }
  return false;
}

template <typename T>
Point<T> clip_to(const Rect<T>& b, const Point<T>& p) noexcept {
  return Point<T>{max_of(b.lo.x, min_of(b.hi.x, p.x)), max_of(b.lo.y, min_of(b.hi.y, p.y))};
}

/// 8 compass directions, L1-normalised (|dx| + |dy| = 1).
constexpr float kDx[8] = {1, 0.5f, 0, -0.5f, -1, -0.5f, 0, 0.5f};
constexpr float kDy[8] = {0, 0.5f, 1, 0.5f, 0, -0.5f, -1, -0.5f};

template <typename T>
struct Candidate {
  Point<T> pos;
  std::uint8_t value = 0;
};

}  // namespace

template <typename T>
T disc_gain(GridView<T> g, const Disc<T>& d, Span<const Disc<T>> claimed) noexcept {
  if (g.n == 0 || g.box == nullptr || !(g.box->lo.x < g.box->hi.x && g.box->lo.y < g.box->hi.y) || !(d.radius > T(0))) return T(0);
  const Rect<T>& b = *g.box;
  const T cw = (b.hi.x - b.lo.x) / static_cast<T>(g.n), ch = (b.hi.y - b.lo.y) / static_cast<T>(g.n);
  const T span = max_of(T(2) * d.radius / cw, T(2) * d.radius / ch);
  std::size_t stride = static_cast<std::size_t>(span / static_cast<T>(kMaxDiscSpan)) + 1;
  const T fx0 = (d.centre.x - d.radius - b.lo.x) / cw, fx1 = (d.centre.x + d.radius - b.lo.x) / cw;
  const T fy0 = (d.centre.y - d.radius - b.lo.y) / ch, fy1 = (d.centre.y + d.radius - b.lo.y) / ch;
  const T top = static_cast<T>(g.n);
  if (fx1 < T(0) || fy1 < T(0) || fx0 >= top || fy0 >= top) return T(0);
  const std::size_t x0 = fx0 <= T(0) ? 0 : static_cast<std::size_t>(fx0), y0 = fy0 <= T(0) ? 0 : static_cast<std::size_t>(fy0);
  const std::size_t x1 = fx1 >= top ? g.n : static_cast<std::size_t>(fx1) + 1, y1 = fy1 >= top ? g.n : static_cast<std::size_t>(fy1) + 1;
  const T r2 = d.radius * d.radius;
  // The claims that can hold a cell centre of this disc (their discs meet its box grown by a
  // cell): the others are never tested per cell. Claims beyond kNearClaims: all are tested.
  constexpr std::size_t kNearClaims = 2 * kMaxRobots;
  Disc<T> near[kNearClaims];
  std::size_t nn = 0;
  Span<const Disc<T>> tested = claimed;
  if (claimed.size() <= kNearClaims) {
    for (const Disc<T>& c : claimed) {
      const T reach_x = c.radius + d.radius + cw, reach_y = c.radius + d.radius + ch;
      const T ox = c.centre.x - d.centre.x, oy = c.centre.y - d.centre.y;
      if ((ox < T(0) ? -ox : ox) <= reach_x && (oy < T(0) ? -oy : oy) <= reach_y) near[nn++] = c;
    }
    tested = Span<const Disc<T>>(near, nn);
  }
  std::uint32_t sum = 0;
  for (std::size_t y = y0; y < y1; y += stride) {
    const T cy = b.lo.y + (static_cast<T>(y) + T(0.5)) * ch;
    for (std::size_t x = x0; x < x1; x += stride) {
      const Point<T> c{b.lo.x + (static_cast<T>(x) + T(0.5)) * cw, cy};
      const T dx = c.x - d.centre.x, dy = c.y - d.centre.y;
      if (dx * dx + dy * dy > r2 || claimed_at(c, tested)) continue;
      sum += grid_age_at(g, x, y);
    }
  }
  return static_cast<T>(sum) * static_cast<T>(stride * stride);
}

template <typename T>
std::size_t choose_frontiers(GridView<T> g, const WorldView<T>& w, Span<const Disc<T>> claimed,
                             const FrontierSettings& settings, Frontier<T>* out, std::size_t max) noexcept {
  const std::size_t n = min_of(w.robots.size(), kMaxRobots);
  if (g.n == 0 || g.box == nullptr || !(g.box->lo.x < g.box->hi.x && g.box->lo.y < g.box->hi.y)) return 0;
  // Claims: the caller's (up to kMaxRobots), then each robot's as it is served.
  Disc<T> claims[2 * kMaxRobots];
  std::size_t nc = 0;
  for (std::size_t q = 0; q < claimed.size() && nc < kMaxRobots; ++q) claims[nc++] = claimed[q];
  std::uint8_t order[kMaxRobots];
  std::size_t moving = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Robot<T>& r = w.robots[i];
    if (!(r.speed * w.tau > T(0))) {
      claims[nc++] = Disc<T>{r.pos, r.sensing};
      continue;
    }
    std::size_t at = moving++;
    while (at > 0 && w.robots[order[at - 1]].id > r.id) {
      order[at] = order[at - 1];
      --at;
    }
    order[at] = static_cast<std::uint8_t>(i);
  }
  const Rect<T>& cells = *g.box;
  const T cell_area = (cells.hi.x - cells.lo.x) * (cells.hi.y - cells.lo.y) / static_cast<T>(g.n * g.n);
  const T ahead = static_cast<T>(settings.ahead_percent) / T(100), far = static_cast<T>(settings.far_percent) / T(100);
  const std::size_t per_robot = settings.per_robot == 0 ? 1 : min_of(std::size_t{settings.per_robot}, kFrontiersPerRobot);
  std::size_t count = 0;
  for (std::size_t k = 0; k < moving; ++k) {
    const std::size_t i = order[k];
    const Robot<T>& r = w.robots[i];
    const T b = r.speed * w.tau;
    const T full = T(3.14159265) * r.sensing * r.sensing / cell_area * static_cast<T>(kMaxCellAge) * (T(1) + ahead + far);
    const Span<const Disc<T>> taken(claims, nc);
    Candidate<T> cand[1 + 16];
    std::size_t nq = 0;
    for (std::size_t s = 0; s < 17; ++s) {
      T step = 0, ux = 0, uy = 0;
      if (s > 0) {
        ux = static_cast<T>(kDx[(s - 1) % 8]);
        uy = static_cast<T>(kDy[(s - 1) % 8]);
        step = s <= 8 ? b : b * T(0.5);
      }
      const Point<T> q = clip_to(w.box, Point<T>{r.pos.x + ux * step, r.pos.y + uy * step});
      bool blocked = false;
      for (const Rect<T>& o : w.obstacles) blocked = blocked || outside_depth(q, o, true) > T(0);
      if (blocked) continue;
      T gain = disc_gain(g, Disc<T>{q, r.sensing}, taken);
      if (s > 0) {
        gain += ahead * disc_gain(g, Disc<T>{clip_to(w.box, Point<T>{q.x + ux * b, q.y + uy * b}), r.sensing}, taken);
        gain += far * disc_gain(g, Disc<T>{clip_to(w.box, Point<T>{q.x + ux * 3 * b, q.y + uy * 3 * b}), r.sensing}, taken);
      }
      const T v = full > T(0) ? static_cast<T>(kMaxFrontierValue) * gain / full + T(0.5) : T(0);
      const std::uint8_t value = v >= static_cast<T>(kMaxFrontierValue) ? kMaxFrontierValue : static_cast<std::uint8_t>(v);
      if (value == 0) continue;
      std::size_t at = nq++;  // by value, the earlier sample first on ties
      while (at > 0 && cand[at - 1].value < value) {
        cand[at] = cand[at - 1];
        --at;
      }
      cand[at] = Candidate<T>{q, value};
    }
    const T half = r.sensing * static_cast<T>(settings.half_percent) / T(100);
    if (nq == 0 || !(half > T(0))) continue;
    std::size_t given = 0;
    Point<T> first{};
    for (std::size_t c = 0; c < nq && given < per_robot && count < max; ++c) {
      if (given > 0) {
        const T dx = cand[c].pos.x - first.x, dy = cand[c].pos.y - first.y;
        if ((dx < 0 ? -dx : dx) <= T(2) * half && (dy < 0 ? -dy : dy) <= T(2) * half) continue;  // overlaps the first
      } else {
        first = cand[c].pos;
      }
      out[count++] = Frontier<T>{cand[c].pos, half, static_cast<std::uint8_t>(i), cand[c].value};
      ++given;
    }
    if (given > 0 && nc < 2 * kMaxRobots) claims[nc++] = Disc<T>{first, r.sensing};
  }
  return count;
}

template float disc_gain(GridView<float>, const Disc<float>&, Span<const Disc<float>>) noexcept;
template double disc_gain(GridView<double>, const Disc<double>&, Span<const Disc<double>>) noexcept;
template std::size_t choose_frontiers(GridView<float>, const WorldView<float>&, Span<const Disc<float>>,
                                      const FrontierSettings&, Frontier<float>*, std::size_t) noexcept;
template std::size_t choose_frontiers(GridView<double>, const WorldView<double>&, Span<const Disc<double>>,
                                      const FrontierSettings&, Frontier<double>*, std::size_t) noexcept;

}  // namespace eta::model
