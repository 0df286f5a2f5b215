// Span<T>: a non-owning view of contiguous elements (C++17 has no std::span).
#pragma once
#include <cstddef>
#include <type_traits>

#include "eta/assert.hpp"
#include "eta/config.hpp"

namespace eta {

template <typename T>
class Span {
 public:
  constexpr Span() noexcept = default;
  constexpr Span(T* data, std::size_t size) noexcept : data_(data), size_(size) {}
  template <std::size_t N>
  constexpr Span(T (&array)[N]) noexcept : data_(array), size_(N) {}  // NOLINT: implicit by design

  constexpr T* data() const noexcept { return data_; }
  constexpr std::size_t size() const noexcept { return size_; }
  constexpr bool empty() const noexcept { return size_ == 0; }
  constexpr T* begin() const noexcept { return data_; }
  constexpr T* end() const noexcept { return data_ + size_; }

  /// @pre i < size(). A bad index is reported and clamped to the last element; on an empty
  /// span the reference is to a zero-initialised dummy (only ever reached after a report).
  T& operator[](std::size_t i) const noexcept {
    if constexpr (kCheckBounds) {
      if (!ETA_ASSERT(i < size_, ErrorCode::IndexOutOfRange)) {
        if (size_ == 0) return empty_fallback();
        i = size_ - 1;
      }
    }
    return data_[i];
  }

 private:
  static T& empty_fallback() noexcept {
    static std::remove_const_t<T> dummy{};  // DEV-002: contract-violation path only
    return dummy;
  }

  T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace eta
