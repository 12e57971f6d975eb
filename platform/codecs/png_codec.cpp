// SPDX-License-Identifier: Apache-2.0
// libpng reports errors by calling back and never returning. Here the callback longjmps, and the
// only setjmp of each direction is in one function that holds nothing with a destructor, so the
// jump skips no C++ cleanup; everything else turns the outcome into a Status.
#include <png.h>
#include <zlib.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <utility>

#include "base/file_io.hpp"
#include "codecs/image_codecs.hpp"

namespace panonav::codecs::detail {
namespace {

// Any one chunk libpng buffers whole (PLTE, tRNS, and whatever a later libpng reads itself):
// libpng's own default, set here so that it holds whatever libpng was built with. Pixel data
// (IDAT) is streamed and bounded by the image size.
constexpr png_alloc_size_t kMaxChunkBytes = 8000000;
// Ancillary chunks libpng keeps; none are kept (see decode_guarded), this bounds a change.
constexpr png_uint_32 kMaxCachedChunks = 128;

struct PngState {
  std::jmp_buf jump;
  char message[256] = {};
  bool truncated = false;
  // Reading: the file's bytes and how far libpng has read.
  const std::uint8_t* bytes = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;
  // Reading: the declared size when it is beyond the limits.
  const ImageLimits* limits = nullptr;
  bool too_large = false;
  png_uint_32 declared_width = 0, declared_height = 0;
  // Reading: why the image could not be allocated (then the error is not the file's fault).
  Status alloc_status;
  // Writing: the temporary file.
  std::FILE* out = nullptr;
};

std::uint32_t read_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// The size IHDR declares, read before libpng so that a size beyond the limits is reported as
// such: libpng's own check of its user limits fails with a bare "exceeds user limit". IHDR is
// the first chunk of every PNG and 13 bytes long; its CRC is checked here too, so that a damaged
// header is still reported (by libpng) as corrupt rather than as too large.
bool peek_declared_size(std::span<const std::uint8_t> bytes, png_uint_32* width,
                        png_uint_32* height) {
  constexpr std::size_t kIhdr = 8, kIhdrEnd = kIhdr + 8 + 13 + 4;
  if (bytes.size() < kIhdrEnd || read_be32(bytes.data() + kIhdr) != 13 ||
      std::memcmp(bytes.data() + kIhdr + 4, "IHDR", 4) != 0) {
    return false;
  }
  const uLong crc = crc32(0L, bytes.data() + kIhdr + 4, 4 + 13);
  if (crc != read_be32(bytes.data() + kIhdrEnd - 4)) return false;
  *width = read_be32(bytes.data() + kIhdr + 8);
  *height = read_be32(bytes.data() + kIhdr + 12);
  return true;
}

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
  // Only the pixels are used (no gamma, background or colour profile is applied), so every
  // ancillary chunk but tRNS is skipped unread. libpng would otherwise allocate a text, EXIF or
  // ICC chunk's declared length before reading it, warning only when that is beyond its chunk
  // limit: 195 bytes declaring a 486 MB eXIf chunk made it reserve 486 MB.
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  // Backstops for the checks below: libpng refuses a wider or taller IHDR itself, and bounds the
  // memory it would take for the chunks it still reads.
  png_set_user_limits(png, state->limits->max_side, state->limits->max_side);
  png_set_chunk_malloc_max(png, kMaxChunkBytes);
  png_set_chunk_cache_max(png, kMaxCachedChunks);
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
  // Fuzzing only (tests/fuzz/fuzz_png.cpp): a mutated chunk would almost always stop at its CRC
  // or the zlib checksum, and the fuzzer would never get past the first chunk it changed.
  png_set_crc_action(png, PNG_CRC_QUIET_USE, PNG_CRC_QUIET_USE);
  png_set_option(png, PNG_IGNORE_ADLER32, PNG_OPTION_ON);
#endif
  png_read_info(png, info);
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  png_get_IHDR(png, info, &width, &height, &bit_depth, &color_type, nullptr, nullptr, nullptr);
  // Before png_read_update_info and the image, which allocate rows for the declared size.
  if (!fits_limits(width, height, *state->limits)) {
    state->too_large = true;
    state->declared_width = width;
    state->declared_height = height;
    return false;
  }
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

// libpng's own writer reports a failed fwrite as a bare "Write Error"; this one says why.
void write_to_file(png_structp png, png_bytep data, std::size_t n) {
  auto* state = static_cast<PngState*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, n, state->out) != n) png_error(png, std::strerror(errno));
}

void flush_file(png_structp png) {
  auto* state = static_cast<PngState*>(png_get_io_ptr(png));
  if (std::fflush(state->out) != 0) png_error(png, std::strerror(errno));
}

bool encode_guarded(png_structp png, png_infop info, PngState* state, const std::uint8_t* data,
                    int width, int height, std::size_t row_stride, int channels) {
  if (setjmp(state->jump) != 0) return false;
  png_set_write_fn(png, state, write_to_file, flush_file);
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

Result<vision::RgbImage> decode_png(std::span<const std::uint8_t> bytes, const std::string& name,
                                    const ImageLimits& limits) {
  png_uint_32 declared_width = 0, declared_height = 0;
  if (peek_declared_size(bytes, &declared_width, &declared_height) &&
      !fits_limits(declared_width, declared_height, limits)) {
    return too_large(name, declared_width, declared_height, limits);
  }
  PngState state;
  state.bytes = bytes.data();
  state.size = bytes.size();
  state.limits = &limits;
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
  if (state.too_large) {
    return too_large(name, state.declared_width, state.declared_height, limits);
  }
  if (state.truncated) return data_loss(name + ": truncated PNG (" + state.message + ")");
  return data_loss(name + ": corrupt PNG: " + state.message);
}

Status encode_png_file(const std::string& path, const std::uint8_t* data, int width, int height,
                       std::size_t row_stride, int channels, std::span<const std::string> inputs) {
  // Destroyed without commit() on any failure below, which removes the temporary file.
  PANONAV_ASSIGN_OR_RETURN(AtomicOutputFile file, AtomicOutputFile::create(path, inputs));
  PngState state;
  state.out = file.stream();
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  png_infop info = png == nullptr ? nullptr : png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return resource_exhausted(path + ": libpng could not start");
  }
  const bool ok = encode_guarded(png, info, &state, data, width, height, row_stride, channels);
  png_destroy_write_struct(&png, &info);
  if (!ok) return io_error(path + ": writing PNG failed: " + state.message);
  return file.commit();
}

}  // namespace panonav::codecs::detail
