#pragma once
// A dense 2D image, row-major (u fastest), for depth, intensity, labels and pictures.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cellguard {

template <class T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, T init = T{})
      : width_(width), height_(height), data_(size_t(width) * size_t(height), init) {}

  int width() const { return width_; }
  int height() const { return height_; }
  int64_t size() const { return int64_t(data_.size()); }
  bool empty() const { return data_.empty(); }
  T& at(int u, int v) { return data_[size_t(v) * size_t(width_) + size_t(u)]; }
  const T& at(int u, int v) const { return data_[size_t(v) * size_t(width_) + size_t(u)]; }
  T& operator[](int64_t i) { return data_[size_t(i)]; }
  const T& operator[](int64_t i) const { return data_[size_t(i)]; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  bool inside(int u, int v) const { return unsigned(u) < unsigned(width_) && unsigned(v) < unsigned(height_); }
  void fill(T value) { std::fill(data_.begin(), data_.end(), value); }
  bool operator==(const Image& o) const {
    return width_ == o.width_ && height_ == o.height_ && data_ == o.data_;
  }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<T> data_;
};

struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb8&) const = default;
};

}  // namespace cellguard
