// SPDX-License-Identifier: Apache-2.0
#include "codecs/image_file.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <vector>

#include "base/file_io.hpp"
#include "codecs/image_codecs.hpp"

namespace panonav::codecs {
namespace {

constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
// SOI followed by the first byte of the next marker; every JPEG (JFIF, Exif, raw) starts so.
constexpr std::array<std::uint8_t, 3> kJpegSignature = {0xFF, 0xD8, 0xFF};

template <std::size_t N>
bool starts_with(std::span<const std::uint8_t> bytes, const std::array<std::uint8_t, N>& sig) {
  return bytes.size() >= N && std::memcmp(bytes.data(), sig.data(), N) == 0;
}

// True when `bytes` is a proper prefix of `sig`: a file cut short inside its signature.
template <std::size_t N>
bool is_prefix_of(std::span<const std::uint8_t> bytes, const std::array<std::uint8_t, N>& sig) {
  return bytes.size() < N && std::memcmp(bytes.data(), sig.data(), bytes.size()) == 0;
}

std::string first_bytes_hex(std::span<const std::uint8_t> bytes) {
  std::string s;
  for (std::size_t i = 0; i < bytes.size() && i < 8; ++i) {
    char buf[4];
    std::snprintf(buf, sizeof buf, "%s%02x", i ? " " : "", bytes[i]);
    s += buf;
  }
  return s;
}

Status check_view(const std::string& path, const void* data, int width, int height,
                  std::size_t row_stride, std::size_t min_stride) {
  if (width <= 0 || height <= 0 || data == nullptr) {
    return invalid_argument(path + ": cannot write an empty image (" + std::to_string(width) + "x" +
                            std::to_string(height) + ")");
  }
  if (row_stride < min_stride) {
    return invalid_argument(path + ": row stride " + std::to_string(row_stride) + " is below " +
                            std::to_string(min_stride));
  }
  return Status::ok();
}

}  // namespace

bool image_io_available() {
  return detail::codecs_available();
}

ImageFormat detect_image_format(std::span<const std::uint8_t> head) {
  if (starts_with(head, kPngSignature)) return ImageFormat::kPng;
  if (starts_with(head, kJpegSignature)) return ImageFormat::kJpeg;
  return ImageFormat::kUnknown;
}

namespace detail {

bool fits_limits(std::uint64_t width, std::uint64_t height, const ImageLimits& limits) {
  // The sides are bounded first, so their product cannot overflow.
  return width <= limits.max_side && height <= limits.max_side &&
         width * height <= limits.max_pixels;
}

Status too_large(const std::string& name, std::uint64_t width, std::uint64_t height,
                 const ImageLimits& limits) {
  return invalid_argument(name + ": declares " + std::to_string(width) + "x" +
                          std::to_string(height) + " pixels, beyond the limit of " +
                          std::to_string(limits.max_pixels) + " pixels and " +
                          std::to_string(limits.max_side) + " per side");
}

}  // namespace detail

Result<vision::RgbImage> decode_image(std::span<const std::uint8_t> bytes, const std::string& name,
                                      const ImageLimits& limits) {
  if (!detail::codecs_available()) {
    return unsupported(name + ": this build has no PNG/JPEG support (PANONAV_WITH_IMAGE_IO=OFF)");
  }
  switch (detect_image_format(bytes)) {
    case ImageFormat::kPng:
      return detail::decode_png(bytes, name, limits);
    case ImageFormat::kJpeg:
      return detail::decode_jpeg(bytes, name, limits);
    case ImageFormat::kUnknown:
      break;
  }
  if (bytes.empty()) return data_loss(name + ": empty file");
  if (is_prefix_of(bytes, kPngSignature) || is_prefix_of(bytes, kJpegSignature)) {
    return data_loss(name + ": truncated inside the file signature (" +
                     std::to_string(bytes.size()) + " bytes)");
  }
  return unsupported(name + ": not a PNG or JPEG file (starts with " + first_bytes_hex(bytes) +
                     ")");
}

Result<vision::RgbImage> read_image_file(const std::string& path, const ImageLimits& limits) {
  PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes,
                           read_input_file(path, kMaxImageFileBytes));
  return decode_image(bytes, path, limits);
}

Status write_png_rgb(const std::string& path, vision::ImageView image,
                     std::span<const std::string> inputs) {
  PANONAV_RETURN_IF_ERROR(check_view(path, image.data, image.width, image.height, image.row_stride,
                                     static_cast<std::size_t>(image.width) * vision::kRgbChannels));
  return detail::encode_png_file(path, image.data, image.width, image.height, image.row_stride,
                                 vision::kRgbChannels, inputs);
}

Status write_png_gray(const std::string& path, vision::GrayView image,
                      std::span<const std::string> inputs) {
  PANONAV_RETURN_IF_ERROR(check_view(path, image.data, image.width, image.height, image.row_stride,
                                     static_cast<std::size_t>(image.width)));
  return detail::encode_png_file(path, image.data, image.width, image.height, image.row_stride, 1,
                                 inputs);
}

}  // namespace panonav::codecs
