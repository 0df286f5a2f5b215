// Explored knowledge in bounded memory: a set of at most N rectangles.
// add(r): a rectangle already covered by a stored one changes nothing; stored rectangles that r
// covers are removed; r is merged with a stored rectangle when their union is a rectangle
// (repeatedly, since a merge can enable another). When the set is full, the smallest stored
// rectangle is evicted if r is larger, otherwise r is dropped: the set never claims more area
// than was explored, and it keeps the largest pieces of what was.
#pragma once
#include "eta/model/world.hpp"

namespace eta::model {

enum class ExploreResult : std::uint8_t {
  Added,    ///< stored (possibly merged)
  Covered,  ///< already inside a stored rectangle
  Evicted,  ///< stored after evicting the smallest rectangle
  Dropped,  ///< the set is full of larger rectangles
  Invalid   ///< lo >= hi or not finite
};

/// Adds r to set (capacity-erased). See the policy above.
template <typename T>
ExploreResult add_explored(VectorView<Rect<T>> set, const Rect<T>& r) noexcept;

extern template ExploreResult add_explored(VectorView<Rect<float>>, const Rect<float>&) noexcept;
extern template ExploreResult add_explored(VectorView<Rect<double>>, const Rect<double>&) noexcept;

}  // namespace eta::model
