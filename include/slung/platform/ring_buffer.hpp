// Fixed-capacity FIFO ring buffer: storage is allocated once in init(), never in push/pop, so
// it can sit inside the allocation-free step loop (tests/test_alloc.cpp).
#pragma once

#include <cstddef>
#include <vector>

namespace slung {

template <class T>
class RingBuffer {
 public:
  // Allocates room for `capacity` elements (at least 1) and empties the buffer.
  void init(std::size_t capacity) {
    buf_.assign(capacity > 0 ? capacity : 1, T{});
    head_ = size_ = 0;
  }
  void clear() { head_ = size_ = 0; }
  std::size_t capacity() const { return buf_.size(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == buf_.size(); }

  // Appends at the back; returns false (and stores nothing) when full.
  bool push(const T& x) {
    if (full()) return false;
    buf_[(head_ + size_) % buf_.size()] = x;
    ++size_;
    return true;
  }
  // Appends at the back, discarding the oldest element when full.
  void push_overwrite(const T& x) {
    if (full()) pop();
    push(x);
  }
  // Removes the oldest element (no-op when empty).
  void pop() {
    if (empty()) return;
    head_ = (head_ + 1) % buf_.size();
    --size_;
  }
  // i = 0 is the oldest element, size() - 1 the newest.
  T& operator[](std::size_t i) { return buf_[(head_ + i) % buf_.size()]; }
  const T& operator[](std::size_t i) const { return buf_[(head_ + i) % buf_.size()]; }
  T& front() { return (*this)[0]; }
  const T& front() const { return (*this)[0]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

 private:
  std::vector<T> buf_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace slung
