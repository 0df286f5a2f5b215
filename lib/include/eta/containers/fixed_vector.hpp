// FixedVector<T, N>: a vector with in-object storage for N elements, and VectorView<T>, the
// capacity-erased view through which algorithms take it (so they are not templated on N).
// T must be default-constructible and trivially destructible (plain data, as on an MCU).
#pragma once
#include <cstddef>
#include <type_traits>

#include "eta/assert.hpp"
#include "eta/containers/span.hpp"
#include "eta/status.hpp"

namespace eta {

template <typename T>
class VectorView {
 public:
  constexpr VectorView(T* data, std::size_t* size, std::size_t capacity) noexcept
      : data_(data), size_(size), capacity_(capacity) {}

  std::size_t size() const noexcept { return *size_; }
  std::size_t capacity() const noexcept { return capacity_; }
  bool empty() const noexcept { return *size_ == 0; }
  bool full() const noexcept { return *size_ == capacity_; }
  T* data() const noexcept { return data_; }
  T* begin() const noexcept { return data_; }
  T* end() const noexcept { return data_ + *size_; }
  Span<T> span() const noexcept { return Span<T>(data_, *size_); }

  /// Appends where the caller guarantees room (a bound it checked or sized for): a full vector is
  /// the caller's bug, reported to the assert handler. @retval Status::Full no room (unchanged).
  Status push_back(const T& value) noexcept {
    if (!ETA_ASSERT(*size_ < capacity_, ErrorCode::ContainerFull)) return Status::Full;
    data_[(*size_)++] = value;
    return Status::Ok;
  }
  /// Appends where running full is an expected outcome (a store the world can fill): no assert.
  /// @retval Status::Full no room (the vector is unchanged); the caller applies its policy.
  Status try_push_back(const T& value) noexcept {
    if (*size_ >= capacity_) return Status::Full;
    data_[(*size_)++] = value;
    return Status::Ok;
  }
  /// @retval Status::Empty nothing to pop.
  Status pop_back() noexcept {
    if (!ETA_ASSERT(*size_ > 0, ErrorCode::ContainerEmpty)) return Status::Empty;
    --*size_;
    return Status::Ok;
  }
  /// Resizes to n (new elements value-initialised). @retval Status::Full n > capacity().
  Status resize(std::size_t n) noexcept {
    if (!ETA_ASSERT(n <= capacity_, ErrorCode::ContainerFull)) return Status::Full;
    for (std::size_t i = *size_; i < n; ++i) data_[i] = T{};
    *size_ = n;
    return Status::Ok;
  }
  /// Removes element i, keeping order. @retval Status::OutOfRange i >= size().
  Status erase(std::size_t i) noexcept {
    if (!ETA_ASSERT(i < *size_, ErrorCode::IndexOutOfRange)) return Status::OutOfRange;
    for (std::size_t j = i + 1; j < *size_; ++j) data_[j - 1] = data_[j];
    --*size_;
    return Status::Ok;
  }
  void clear() noexcept { *size_ = 0; }

  /// @pre i < size(); a bad index is reported and clamped (never out of the storage).
  T& operator[](std::size_t i) const noexcept { return data_[checked(i)]; }
  T& back() const noexcept { return data_[checked(*size_ - 1)]; }

 private:
  std::size_t checked(std::size_t i) const noexcept {
    if constexpr (kCheckBounds) {
      if (!ETA_ASSERT(i < *size_, ErrorCode::IndexOutOfRange)) return *size_ == 0 ? 0 : *size_ - 1;
    }
    return i;
  }
  T* data_;
  std::size_t* size_;
  std::size_t capacity_;
};

template <typename T, std::size_t N>
class FixedVector {
  static_assert(N > 0, "FixedVector needs a capacity of at least 1");
  static_assert(std::is_trivially_destructible_v<T>, "FixedVector holds plain data only");
  static_assert(std::is_default_constructible_v<T>, "FixedVector elements are default-constructed");

 public:
  constexpr FixedVector() noexcept = default;

  VectorView<T> view() noexcept { return VectorView<T>(data_, &size_, N); }
  VectorView<const T> view() const noexcept {
    return VectorView<const T>(data_, const_cast<std::size_t*>(&size_), N);  // DEV-001: read-only view
  }
  Span<T> span() noexcept { return Span<T>(data_, size_); }
  Span<const T> span() const noexcept { return Span<const T>(data_, size_); }

  static constexpr std::size_t capacity() noexcept { return N; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == N; }
  T* data() noexcept { return data_; }
  const T* data() const noexcept { return data_; }
  T* begin() noexcept { return data_; }
  T* end() noexcept { return data_ + size_; }
  const T* begin() const noexcept { return data_; }
  const T* end() const noexcept { return data_ + size_; }

  Status push_back(const T& v) noexcept { return view().push_back(v); }
  Status try_push_back(const T& v) noexcept { return view().try_push_back(v); }
  Status pop_back() noexcept { return view().pop_back(); }
  Status resize(std::size_t n) noexcept { return view().resize(n); }
  Status erase(std::size_t i) noexcept { return view().erase(i); }
  void clear() noexcept { size_ = 0; }
  T& operator[](std::size_t i) noexcept { return view()[i]; }
  const T& operator[](std::size_t i) const noexcept { return view()[i]; }
  T& back() noexcept { return view().back(); }

 private:
  T data_[N]{};
  std::size_t size_ = 0;
};

}  // namespace eta
