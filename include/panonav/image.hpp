// SPDX-License-Identifier: Apache-2.0
// Pixel buffers as borrowed views (the per-frame currency: a camera buffer, an engine input, a
// depth or label map) and one owned RGB image for load time. Views never own or free; the caller
// keeps the memory alive for as long as the view is used.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "panonav/status.hpp"

namespace panonav {

inline constexpr int kRgbChannels = 3;

// 8-bit RGB, interleaved (R, G, B per pixel). row_stride is in bytes and may exceed width * 3,
// so a view can cover a padded driver buffer or a crop of a larger image.
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;

  const std::uint8_t* row(int y) const { return data + static_cast<std::size_t>(y) * row_stride; }
};

struct MutableImageView {
  std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;  // bytes

  std::uint8_t* row(int y) const { return data + static_cast<std::size_t>(y) * row_stride; }
  operator ImageView() const { return {data, width, height, row_stride}; }  // NOLINT
};

// Float RGB, H x W x 3 interleaved (the network's NHWC input for batch 1), values nominally in
// [0, 1]. row_stride is in floats, at least width * 3.
struct FloatImageView {
  const float* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;

  const float* row(int y) const { return data + static_cast<std::size_t>(y) * row_stride; }
};

struct MutableFloatImageView {
  float* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;  // floats

  float* row(int y) const { return data + static_cast<std::size_t>(y) * row_stride; }
  operator FloatImageView() const { return {data, width, height, row_stride}; }  // NOLINT
};

// One value per pixel: 8-bit grey images, class labels, depth in metres. row_stride is in
// elements (not bytes), at least width.
template <typename T>
struct PlaneView {
  const T* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;

  const T* row(int y) const { return data + static_cast<std::size_t>(y) * row_stride; }
};

template <typename T>
struct MutablePlaneView {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;

  T* row(int y) const { return data + static_cast<std::size_t>(y) * row_stride; }
  operator PlaneView<T>() const { return {data, width, height, row_stride}; }  // NOLINT
};

using GrayView = PlaneView<std::uint8_t>;
using LabelView = PlaneView<std::uint8_t>;  // class index per pixel
using DepthView = PlaneView<float>;         // metres per pixel

// An owned, tightly packed (row stride = width * 3), 64-byte aligned RGB image. Allocated once
// when a file is loaded or a buffer is set up, never on the per-frame path.
class RgbImage {
 public:
  RgbImage() = default;
  // Zero-filled; fails (instead of throwing) for non-positive sizes (InvalidArgument), more than
  // kMaxPixels pixels or when memory runs out (ResourceExhausted).
  static Result<RgbImage> create(int width, int height);

  // Enough for a 16k x 8k panorama; larger requests are treated as corrupt headers.
  static constexpr std::size_t kMaxPixels = std::size_t{1} << 27;

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t row_stride() const { return static_cast<std::size_t>(width_) * kRgbChannels; }
  std::uint8_t* data() { return pixels_.get(); }
  const std::uint8_t* data() const { return pixels_.get(); }
  ImageView view() const { return {data(), width_, height_, row_stride()}; }
  MutableImageView mutable_view() { return {data(), width_, height_, row_stride()}; }

 private:
  struct Free {
    void operator()(std::uint8_t* p) const noexcept;
  };
  std::unique_ptr<std::uint8_t, Free> pixels_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace panonav
