#include "eta/model/explored.hpp"

#include "eta/detail/numeric.hpp"

namespace eta::model {
namespace {
using eta::detail::finite;
/// The union of a and b when it is a rectangle (they share a full side, or one covers the other).
template <typename T>
bool union_is_rect(const Rect<T>& a, const Rect<T>& b, Rect<T>* out) noexcept {
  const bool same_x = a.lo.x == b.lo.x && a.hi.x == b.hi.x;
  const bool same_y = a.lo.y == b.lo.y && a.hi.y == b.hi.y;
  if (same_x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y) {
    *out = Rect<T>{{a.lo.x, a.lo.y < b.lo.y ? a.lo.y : b.lo.y}, {a.hi.x, a.hi.y > b.hi.y ? a.hi.y : b.hi.y}};
    return true;
  }
  if (same_y && a.lo.x <= b.hi.x && b.lo.x <= a.hi.x) {
    *out = Rect<T>{{a.lo.x < b.lo.x ? a.lo.x : b.lo.x, a.lo.y}, {a.hi.x > b.hi.x ? a.hi.x : b.hi.x, a.hi.y}};
    return true;
  }
  return false;
}
}  // namespace

template <typename T>
ExploreResult add_explored(VectorView<Rect<T>> set, const Rect<T>& r) noexcept {
  if (!finite(r.lo.x) || !finite(r.lo.y) || !finite(r.hi.x) || !finite(r.hi.y) || !(r.lo.x < r.hi.x) ||
      !(r.lo.y < r.hi.y)) {
    return ExploreResult::Invalid;
  }
  for (const Rect<T>& s : set) {
    if (s.contains(r)) return ExploreResult::Covered;
  }
  Rect<T> cur = r;
  // Remove what cur covers and merge while a union is a rectangle; every merge grows cur.
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i < set.size();) {
      Rect<T> merged;
      if (cur.contains(set[i])) {
        (void)set.erase(i);
        changed = true;
      } else if (union_is_rect(cur, set[i], &merged)) {
        cur = merged;
        (void)set.erase(i);
        changed = true;
      } else {
        ++i;
      }
    }
  }
  if (!set.full()) {
    (void)set.push_back(cur);
    return ExploreResult::Added;
  }
  std::size_t smallest = 0;
  for (std::size_t i = 1; i < set.size(); ++i) {
    if (set[i].area() < set[smallest].area()) smallest = i;
  }
  if (!(cur.area() > set[smallest].area())) return ExploreResult::Dropped;
  set[smallest] = cur;
  return ExploreResult::Evicted;
}

template ExploreResult add_explored(VectorView<Rect<float>>, const Rect<float>&) noexcept;
template ExploreResult add_explored(VectorView<Rect<double>>, const Rect<double>&) noexcept;

}  // namespace eta::model
