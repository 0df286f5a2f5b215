// Small numeric helpers shared by the solver and the model (no <cmath>: they must behave the
// same on every target, with or without -ffast-math).
#pragma once

namespace eta::detail {

template <typename T>
constexpr bool finite(T v) noexcept {
  return v - v == T(0);  // false for NaN and +-inf
}
template <typename T>
constexpr T abs_of(T v) noexcept {
  return v < 0 ? -v : v;
}
template <typename T>
constexpr T max_of(T a, T b) noexcept {
  return a > b ? a : b;
}
template <typename T>
constexpr T min_of(T a, T b) noexcept {
  return a < b ? a : b;
}
/// floor for |v| < 1e15; larger magnitudes (and non-finite values) are returned unchanged.
template <typename T>
constexpr T floor_of(T v) noexcept {
  if (!(v < T(1e15) && v > T(-1e15))) return v;
  const T t = static_cast<T>(static_cast<long long>(v));
  return t > v ? t - T(1) : t;
}

}  // namespace eta::detail
