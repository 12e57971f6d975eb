// SPDX-License-Identifier: Apache-2.0
// libpng reports errors by calling back and never returning. Here the callback longjmps, and the
// only setjmp of each direction is in one function that holds nothing with a destructor, so the
// jump skips no C++ cleanup; everything else turns the outcome into a Status.
#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <utility>

#include "replay/image_codecs.hpp"

namespace panonav::replay::detail {
namespace {

struct PngState {
  std::jmp_buf jump;
  char message[256] = {};
  bool truncated = false;
  // Reading: the file's bytes and how far libpng has read.
  const std::uint8_t* bytes = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;
  // Reading: why the image could not be allocated (then the error is not the file's fault).
  Status alloc_status;
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  std::longjmp(state->jump, 1);
}

// Warnings are recoverable oddities (a bad CRC in an ancillary chunk, an unknown chunk); the
// image still decodes correctly, so they are not worth failing a load for.
void on_png_warning(png_structp, png_const_charp) {}

void read_from_memory(png_structp png, png_bytep out, std::size_t n) {
  auto* state = static_cast<PngState*>(png_get_io_ptr(png));
  if (n > state->size - state->pos) {
    state->truncated = true;
    png_error(png, "unexpected end of file");
  }
  std::memcpy(out, state->bytes + state->pos, n);
  state->pos += n;
}

// The Result built here is gone before libpng runs again, so no later longjmp can skip it.
bool allocate_image(PngState* state, vision::RgbImage* image, png_uint_32 width,
                    png_uint_32 height) {
  if (width > 0x7FFFFFFF || height > 0x7FFFFFFF) {
    std::snprintf(state->message, sizeof state->message, "%ux%u is too large",
                  static_cast<unsigned>(width), static_cast<unsigned>(height));
    return false;
  }
  Result<vision::RgbImage> made =
      vision::RgbImage::create(static_cast<int>(width), static_cast<int>(height));
  if (!made) {
    state->alloc_status = made.status();
    return false;
  }
  *image = std::move(made).value();
  return true;
}

bool decode_guarded(png_structp png, png_infop info, PngState* state, vision::RgbImage* image) {
  if (setjmp(state->jump) != 0) return false;
  png_set_read_fn(png, state, read_from_memory);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  // Every colour type and depth becomes 8-bit RGB: palettes and low-depth grey expand to 8 bits
  // (tRNS to alpha, which is then dropped), 16-bit samples are rounded rather than truncated.
  png_set_expand(png);
  png_set_scale_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<std::size_t>(width) * vision::kRgbChannels) {
    std::snprintf(state->message, sizeof state->message, "unexpected row layout after conversion");
    return false;
  }
  if (!allocate_image(state, image, width, height)) return false;
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 y = 0; y < height; ++y) {
      png_read_row(png, image->data() + static_cast<std::size_t>(y) * image->row_stride(), nullptr);
    }
  }
  // Reading to IEND is what notices a file cut short after the last pixel row.
  png_read_end(png, nullptr);
  return true;
}

bool encode_guarded(png_structp png, png_infop info, PngState* state, std::FILE* file,
                    const std::uint8_t* data, int width, int height, std::size_t row_stride,
                    int channels) {
  if (setjmp(state->jump) != 0) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    png_write_row(png, data + static_cast<std::size_t>(y) * row_stride);
  }
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

bool codecs_available() {
  return true;
}

Result<vision::RgbImage> decode_png(std::span<const std::uint8_t> bytes, const std::string& name) {
  PngState state;
  state.bytes = bytes.data();
  state.size = bytes.size();
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  if (png == nullptr) return resource_exhausted(name + ": libpng could not start");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return resource_exhausted(name + ": libpng could not start");
  }
  vision::RgbImage image;
  const bool ok = decode_guarded(png, info, &state, &image);
  png_destroy_read_struct(&png, &info, nullptr);
  if (ok) return image;
  if (!state.alloc_status.is_ok()) {
    return Status(state.alloc_status.code(), name + ": " + state.alloc_status.message());
  }
  if (state.truncated) return data_loss(name + ": truncated PNG (" + state.message + ")");
  return data_loss(name + ": corrupt PNG: " + state.message);
}

Status encode_png_file(const std::string& path, const std::uint8_t* data, int width, int height,
                       std::size_t row_stride, int channels) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return io_error(path + ": cannot create: " + std::strerror(errno));
  PngState state;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  png_infop info = png == nullptr ? nullptr : png_create_info_struct(png);
  bool ok = info != nullptr;
  if (ok) ok = encode_guarded(png, info, &state, file, data, width, height, row_stride, channels);
  png_destroy_write_struct(&png, &info);
  const bool closed = std::fclose(file) == 0;
  if (ok && closed) return Status::ok();
  std::remove(path.c_str());
  if (!ok && png == nullptr) return resource_exhausted(path + ": libpng could not start");
  return io_error(path + ": writing PNG failed: " +
                  (ok ? std::string(std::strerror(errno)) : std::string(state.message)));
}

}  // namespace panonav::replay::detail
