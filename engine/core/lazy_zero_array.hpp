#pragma once
// LazyZeroArray: a fixed-size array of a trivial type that starts as all zero bytes, taken
// from calloc. A large one (over glibc's mapping threshold, 32 MB: memory_policy.hpp) is
// fresh pages that the OS maps in, zeroed, on first touch, so its memory grows with the part
// a search touches (a corridor across a mine), not with the map's extent; nothing is written
// to make it. A smaller one comes from the heap, zeroed by calloc: for the bundled maps'
// searches that is 5 % faster than mapping fresh pages each time (measured).
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

namespace drift {

template <class T>
class LazyZeroArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_default_constructible_v<T>,
                "all zero bytes must be a valid T");

 public:
  LazyZeroArray() = default;
  explicit LazyZeroArray(std::size_t n) : data_(static_cast<T*>(std::calloc(n == 0 ? 1 : n, sizeof(T)))), size_(n) {
    if (!data_) throw std::bad_alloc();
  }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_.get()[i]; }
  const T& operator[](std::size_t i) const { return data_.get()[i]; }
  T* begin() { return data_.get(); }
  T* end() { return data_.get() + size_; }
  const T* data() const { return data_.get(); }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t size_ = 0;
};

}  // namespace drift
