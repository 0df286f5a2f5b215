#include "eta/model/evaluator.hpp"

namespace eta::model {
namespace {
template <typename T>
T dist2(const Point<T>& a, const Point<T>& b) noexcept {
  const T dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}
}  // namespace

Weights lexicographic_weights(std::size_t robots, std::size_t explored, std::size_t frontier_most) noexcept {
  const auto n = static_cast<std::int64_t>(robots);
  const auto pairs = n * (n - 1) / 2;
  Weights w;
  w.delta = 1;
  w.gamma = n * static_cast<std::int64_t>(explored) + static_cast<std::int64_t>(frontier_most) + 1;
  w.beta = w.gamma * (pairs + 1);
  w.alpha = w.beta * (pairs + 1);
  return w;
}

Weights resolve_weights(const Weights& w, std::size_t robots, std::size_t explored, std::size_t frontier_most) noexcept {
  return w.automatic() ? lexicographic_weights(robots, explored, frontier_most) : w;
}

template <typename T>
std::size_t frontier_most(const WorldView<T>& w) noexcept {
  std::size_t most = 0;
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    std::uint8_t best = 0;
    for (const Frontier<T>& f : w.frontiers) {
      if (f.robot == i && f.value > best) best = f.value;
    }
    most += best;
  }
  return most;
}

template <typename T>
std::size_t link_components(Span<const Robot<T>> robots, Span<const Point<T>> positions,
                            std::uint8_t* component) noexcept {
  const std::size_t n = positions.size() < kMaxRobots ? positions.size() : kMaxRobots;
  for (std::size_t i = 0; i < n; ++i) component[i] = 0xFF;
  std::uint8_t count = 0;
  std::uint8_t stack[kMaxRobots];
  for (std::size_t seed = 0; seed < n; ++seed) {  // iterative flood fill
    if (component[seed] != 0xFF) continue;
    std::size_t top = 0;
    stack[top++] = static_cast<std::uint8_t>(seed);
    component[seed] = count;
    while (top > 0) {
      const std::size_t i = stack[--top];
      for (std::size_t j = 0; j < n; ++j) {
        if (component[j] != 0xFF) continue;
        const T c = robots[i].comm < robots[j].comm ? robots[i].comm : robots[j].comm;
        if (dist2(positions[i], positions[j]) <= c * c) {
          component[j] = count;
          stack[top++] = static_cast<std::uint8_t>(j);
        }
      }
    }
    ++count;
  }
  return count;
}

template <typename T>
Score evaluate(const WorldView<T>& w, Span<const Point<T>> positions, const Weights& wt) noexcept {
  Score s;
  const std::size_t n = positions.size() < w.robots.size() ? positions.size() : w.robots.size();
  if (n > kMaxRobots) return s;
  // T: coverage (squared distances: no square root, exact comparisons).
  for (std::size_t k = 0; k < w.targets.size() && k < kMaxTargets; ++k) {
    std::uint32_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const T r = w.robots[i].sensing;
      if (dist2(positions[i], w.targets[k].pos) <= r * r) {
        s.covers[i][k / 32] |= std::uint32_t{1} << (k % 32);
        ++count;
      }
    }
    if (count >= w.targets[k].required) ++s.covered;
  }
  // C: connected pairs, from the components of the link graph.
  std::uint8_t component[kMaxRobots];
  const std::size_t comps = link_components(w.robots, Span<const Point<T>>(positions.data(), n), component);
  for (std::size_t c = 0; c < comps; ++c) {
    std::uint32_t size = 0;
    for (std::size_t i = 0; i < n; ++i) size += component[i] == c ? 1u : 0u;
    s.connected += size * (size - 1) / 2;
  }
  // A: pairs whose sensing discs do not overlap (touching is fine).
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const T r = w.robots[i].sensing + w.robots[j].sensing;
      if (dist2(positions[i], positions[j]) >= r * r) ++s.apart;
    }
  }
  // E: explored rectangles each robot ends outside of (a boundary point is outside, as for
  // obstacles: the MILP's side constraints allow it).
  const std::size_t explorers = w.explorer_count() < n ? w.explorer_count() : n;  // never past the positions given
  for (std::size_t i = 0; i < explorers; ++i) {
    for (const Rect<T>& e : w.explored) {
      if (!e.interior_contains(positions[i])) ++s.explore;
    }
  }
  // E, new ground: the frontiers whose robot ends in their square (their robot must be placed).
  for (const Frontier<T>& f : w.frontiers) {
    if (f.robot >= n) continue;
    const Point<T>& q = positions[f.robot];
    const T dx = q.x - f.pos.x, dy = q.y - f.pos.y;
    if (dx <= f.half && -dx <= f.half && dy <= f.half && -dy <= f.half) s.new_ground += f.value;
  }
  s.explore += s.new_ground;
  s.weighted = wt.sum(s.covered, s.connected, s.apart, s.explore);
  return s;
}

template std::size_t frontier_most(const WorldView<float>&) noexcept;
template std::size_t frontier_most(const WorldView<double>&) noexcept;
template std::size_t link_components(Span<const Robot<float>>, Span<const Point<float>>, std::uint8_t*) noexcept;
template std::size_t link_components(Span<const Robot<double>>, Span<const Point<double>>, std::uint8_t*) noexcept;
template Score evaluate(const WorldView<float>&, Span<const Point<float>>, const Weights&) noexcept;
template Score evaluate(const WorldView<double>&, Span<const Point<double>>, const Weights&) noexcept;

}  // namespace eta::model
