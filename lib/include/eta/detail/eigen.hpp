// The only way lib/ includes Eigen. eigen_assert is routed to eta's always-on handler so that
// Eigen's checks survive NDEBUG, and Eigen may never allocate (fixed-size types only).
#pragma once
#include "eta/assert.hpp"

#ifdef eigen_assert
#error "eta/detail/eigen.hpp must be the first Eigen include of a translation unit"
#endif
#define eigen_assert(x)                                                                     \
  do {                                                                                      \
    if (!(x)) ::eta::assert_failed(::eta::ErrorCode::EigenAssert, __FILE__, __LINE__);      \
  } while (false)

#ifndef EIGEN_NO_MALLOC
#define EIGEN_NO_MALLOC
#endif
#ifndef EIGEN_STACK_ALLOCATION_LIMIT
#define EIGEN_STACK_ALLOCATION_LIMIT 1024  // [bytes] per fixed-size object on the stack
#endif
#ifndef EIGEN_NO_IO
#define EIGEN_NO_IO  // no iostream in lib/
#endif

#include <Eigen/Core>

namespace eta {
template <typename T>
using Vec2T = Eigen::Matrix<T, 2, 1>;
}  // namespace eta
