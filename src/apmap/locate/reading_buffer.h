// A growable array of Readings that grows in place: realloc, which for a large block remaps its
// pages (mremap on Linux) instead of copying them into a second block as a std::vector must.
// So one AP's millions of readings are held once while they are read, even at the moment the
// array grows (a vector holds old and new, up to 3× the rows; issue 9), and untouched capacity
// costs address space, not memory. Reading is trivially copyable, which is what makes a
// realloc'ed block hold the same readings.
#pragma once

#include <cstddef>
#include <type_traits>

#include "apmap/locate/reading.h"

namespace apmap::locate {

class ReadingBuffer {
 public:
  static_assert(std::is_trivially_copyable_v<Reading>);

  ReadingBuffer() = default;
  ~ReadingBuffer();
  ReadingBuffer(ReadingBuffer&& other) noexcept;
  ReadingBuffer& operator=(ReadingBuffer&& other) noexcept;
  ReadingBuffer(const ReadingBuffer&) = delete;
  ReadingBuffer& operator=(const ReadingBuffer&) = delete;

  void push_back(const Reading& r);  // throws std::bad_alloc
  // Keeps the readings for which keep(r) is true, in order, and gives the rest back.
  template <class Keep>
  void KeepIf(Keep keep) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < size_; ++k) {
      if (keep(data_[k])) data_[n++] = data_[k];
    }
    size_ = n;
    ShrinkToFit();
  }
  void ShrinkToFit();

  const Reading* begin() const { return data_; }
  const Reading* end() const { return data_ + size_; }
  const Reading* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Reading& operator[](std::size_t k) const { return data_[k]; }

 private:
  void Reallocate(std::size_t capacity);

  Reading* data_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;
};

}  // namespace apmap::locate
