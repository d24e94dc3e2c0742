#include "apmap/locate/reading_buffer.h"

#include <cstdlib>
#include <new>
#include <utility>

namespace apmap::locate {

ReadingBuffer::~ReadingBuffer() { std::free(data_); }

ReadingBuffer::ReadingBuffer(ReadingBuffer&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      capacity_(std::exchange(other.capacity_, 0)) {}

ReadingBuffer& ReadingBuffer::operator=(ReadingBuffer&& other) noexcept {
  if (this != &other) {
    std::free(data_);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    capacity_ = std::exchange(other.capacity_, 0);
  }
  return *this;
}

void ReadingBuffer::Reallocate(std::size_t capacity) {
  if (capacity == 0) {
    std::free(data_);
    data_ = nullptr;
    capacity_ = 0;
    return;
  }
  if (capacity > static_cast<std::size_t>(-1) / sizeof(Reading)) throw std::bad_alloc();
  void* grown = std::realloc(data_, capacity * sizeof(Reading));
  if (grown == nullptr) throw std::bad_alloc();  // data_ is still valid
  data_ = static_cast<Reading*>(grown);
  capacity_ = capacity;
}

void ReadingBuffer::push_back(const Reading& r) {
  // Growth by half: a remapped block costs nothing to grow, a small one little to copy.
  if (size_ == capacity_) Reallocate(capacity_ < 8 ? 8 : capacity_ + capacity_ / 2);
  data_[size_++] = r;
}

void ReadingBuffer::ShrinkToFit() {
  if (size_ < capacity_) Reallocate(size_);
}

}  // namespace apmap::locate
