#pragma once
// A fixed-size array of a trivial type, zero-initialised by the operating system: calloc
// hands a large block over as untouched zero pages, so a replay buffer sized for a whole
// run costs memory (and page faults) only as it fills, where std::vector would write every
// byte up front before the first step. Too large a request throws std::bad_alloc here,
// not later on first touch.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>

namespace rotorlab {

template <class T>
class ZeroedArray {
  static_assert(std::is_trivial_v<T>, "ZeroedArray holds plain numbers: all-zero bytes must be a value");

 public:
  explicit ZeroedArray(size_t n) : data_(n ? static_cast<T*>(std::calloc(n, sizeof(T))) : nullptr), size_(n) {
    if (n && !data_) throw std::bad_alloc();
  }
  ~ZeroedArray() { std::free(data_); }
  ZeroedArray(ZeroedArray&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}
  ZeroedArray& operator=(ZeroedArray&& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    return *this;
  }
  ZeroedArray(const ZeroedArray&) = delete;
  ZeroedArray& operator=(const ZeroedArray&) = delete;

  size_t size() const { return size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }

 private:
  T* data_;
  size_t size_;
};

}  // namespace rotorlab
