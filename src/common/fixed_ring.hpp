// The last N values pushed, in storage that is part of the object: a scan-path
// history (a supervisor's window, a noise estimator's residuals) takes all its
// memory at construction, and push() and newest() are O(1), never allocate,
// never throw.
#pragma once

#include <array>
#include <cstddef>

namespace stiction {

/// A ring of capacity N. push() overwrites the oldest value once N are held;
/// newest(age) reads by age, 0 being the value pushed last.
template <typename T, std::size_t N>
class FixedRing {
  static_assert(N > 0, "a ring holds at least one value");

 public:
  /// Forget every value (size() 0); the storage is kept.
  void clear() noexcept {
    head_ = 0;
    size_ = 0;
  }

  void push(const T& value) noexcept {
    data_[head_] = value;
    head_ = head_ + 1 == N ? 0 : head_ + 1;
    if (size_ < N) ++size_;
  }

  /// The value pushed `age` pushes ago. Precondition: age < size().
  [[nodiscard]] const T& newest(std::size_t age) const noexcept {
    return data_[(head_ + N - 1 - age) % N];
  }

  /// Values held: the pushes since clear(), at most N.
  [[nodiscard]] std::size_t size() const noexcept { return size_; }

 private:
  std::array<T, N> data_{};
  std::size_t head_ = 0;  // the slot the next push writes
  std::size_t size_ = 0;
};

}  // namespace stiction
