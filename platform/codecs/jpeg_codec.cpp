// SPDX-License-Identifier: Apache-2.0
// libjpeg reports fatal errors through error_exit, which must not return. Here it longjmps to
// the one setjmp, in decode_guarded, a function that holds nothing with a destructor, so the
// jump skips no C++ cleanup; the caller turns the outcome into a Status.
#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <utility>

// jpeglib.h needs FILE and size_t declared before it.
#include <jerror.h>
#include <jpeglib.h>

#include "codecs/image_codecs.hpp"
#include "vision/mjpeg_decoder_warnings.hpp"

namespace panonav::codecs::detail {
namespace {

enum class Failure : std::uint8_t {
  kLibjpeg,       // libjpeg's error or a fatal warning, in message / code
  kTruncated,     // the data ended early
  kCmyk,          // a colour space we do not convert
  kTooLarge,      // the declared size is beyond the limits
  kTooManyScans,  // more progressive scans than limits.max_scans
  kChannels,      // the decoder did not give RGB
  kAllocation,    // the image could not be allocated (alloc_status)
};

struct JpegState {
  jpeg_error_mgr mgr;  // first, so that cinfo->err can be cast back to the whole state
  jpeg_progress_mgr progress;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  int code;
  Failure failure;
  int max_scans;
  Status* alloc_status;  // why the image could not be allocated, if it could not
};

JpegState* state_of(j_common_ptr cinfo) {
  return reinterpret_cast<JpegState*>(cinfo->err);
}

[[noreturn]] void on_jpeg_error(j_common_ptr cinfo) {
  JpegState* state = state_of(cinfo);
  (*cinfo->err->format_message)(cinfo, state->message);
  state->code = cinfo->err->msg_code;
  std::longjmp(state->jump, 1);
}

// libjpeg warns about damaged data and then decodes something else in its place (see
// vision/mjpeg_decoder_warnings.hpp); a damaged file must fail instead of loading as a picture
// that is partly grey or wrong.
void on_jpeg_message(j_common_ptr cinfo, int level) {
  if (level >= 0) return;  // trace messages
  if (vision::detail::jpeg_warning_is_harmless(cinfo->err->msg_code)) {
    ++cinfo->err->num_warnings;
    return;
  }
  if (cinfo->err->msg_code == JWRN_JPEG_EOF) state_of(cinfo)->failure = Failure::kTruncated;
  on_jpeg_error(cinfo);
}

// Called between the iMCU rows and scans of a multi-scan image while libjpeg buffers it.
void on_jpeg_progress(j_common_ptr cinfo) {
  JpegState* state = state_of(cinfo);
  const int scans = reinterpret_cast<j_decompress_ptr>(cinfo)->input_scan_number;
  if (scans > state->max_scans) {
    state->failure = Failure::kTooManyScans;
    std::longjmp(state->jump, 1);
  }
}

// The Result built here is gone before libjpeg runs again, so no later longjmp can skip it.
bool allocate_image(JpegState* state, vision::RgbImage* image, JDIMENSION width,
                    JDIMENSION height) {
  Result<vision::RgbImage> made =
      vision::RgbImage::create(static_cast<int>(width), static_cast<int>(height));
  if (!made) {
    *state->alloc_status = made.status();
    state->failure = Failure::kAllocation;
    return false;
  }
  *image = std::move(made).value();
  return true;
}

bool decode_guarded(jpeg_decompress_struct* cinfo, JpegState* state, const std::uint8_t* bytes,
                    std::size_t size, const ImageLimits& limits, vision::RgbImage* image) {
  if (setjmp(state->jump) != 0) return false;
  jpeg_create_decompress(cinfo);
  // Bounds the whole-image buffers of progressive JPEG, the only allocation that grows with the
  // image beyond a few rows; past it libjpeg fails with "backing store not supported".
  cinfo->mem->max_memory_to_use = static_cast<long>(limits.max_decoder_bytes);
  cinfo->progress = &state->progress;
  jpeg_mem_src(cinfo, bytes, static_cast<unsigned long>(size));
  jpeg_read_header(cinfo, TRUE);
  // Before jpeg_start_decompress, which allocates for the declared size.
  if (!fits_limits(cinfo->image_width, cinfo->image_height, limits)) {
    state->failure = Failure::kTooLarge;
    return false;
  }
  if (cinfo->jpeg_color_space == JCS_CMYK || cinfo->jpeg_color_space == JCS_YCCK) {
    state->failure = Failure::kCmyk;
    return false;
  }
  cinfo->out_color_space = JCS_RGB;
  jpeg_start_decompress(cinfo);
  if (cinfo->output_components != vision::kRgbChannels) {
    std::snprintf(state->message, sizeof state->message, "decoder gave %d channels, not 3",
                  cinfo->output_components);
    state->failure = Failure::kChannels;
    return false;
  }
  if (!allocate_image(state, image, cinfo->output_width, cinfo->output_height)) return false;
  while (cinfo->output_scanline < cinfo->output_height) {
    JSAMPROW row =
        image->data() + static_cast<std::size_t>(cinfo->output_scanline) * image->row_stride();
    jpeg_read_scanlines(cinfo, &row, 1);
  }
  // Reads up to EOI, so a file missing only its last bytes is still reported as truncated.
  jpeg_finish_decompress(cinfo);
  return true;
}

}  // namespace

Result<vision::RgbImage> decode_jpeg(std::span<const std::uint8_t> bytes, const std::string& name,
                                     const ImageLimits& limits) {
  jpeg_decompress_struct cinfo{};
  JpegState state{};
  Status alloc_status;
  state.alloc_status = &alloc_status;
  state.failure = Failure::kLibjpeg;
  state.max_scans = limits.max_scans;
  state.progress.progress_monitor = on_jpeg_progress;
  cinfo.err = jpeg_std_error(&state.mgr);
  state.mgr.error_exit = on_jpeg_error;
  state.mgr.emit_message = on_jpeg_message;
  vision::RgbImage image;
  const bool ok = decode_guarded(&cinfo, &state, bytes.data(), bytes.size(), limits, &image);
  const JDIMENSION width = cinfo.image_width, height = cinfo.image_height;
  jpeg_destroy_decompress(&cinfo);
  if (ok) return image;
  switch (state.failure) {
    case Failure::kAllocation:
      return Status(alloc_status.code(), name + ": " + alloc_status.message());
    case Failure::kCmyk:
      return unsupported(name + ": CMYK/YCCK JPEG is not supported");
    case Failure::kTooLarge:
      return too_large(name, width, height, limits);
    case Failure::kTooManyScans:
      return invalid_argument(name + ": more than " + std::to_string(limits.max_scans) +
                              " progressive scans");
    case Failure::kTruncated:
      return data_loss(name + ": truncated JPEG (" + state.message + ")");
    case Failure::kChannels:
    case Failure::kLibjpeg:
      break;
  }
  if (state.code == JERR_BAD_PRECISION || state.code == JERR_CONVERSION_NOTIMPL) {
    return unsupported(name + ": unsupported JPEG: " + state.message);
  }
  if (state.code == JERR_NO_BACKING_STORE || state.code == JERR_OUT_OF_MEMORY) {
    return resource_exhausted(name + ": decoding this " + std::to_string(width) + "x" +
                              std::to_string(height) + " JPEG needs more than the " +
                              std::to_string(limits.max_decoder_bytes) +
                              " bytes of decoder memory allowed (" + state.message + ")");
  }
  return data_loss(name + ": corrupt JPEG: " + state.message);
}

}  // namespace panonav::codecs::detail
