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

#include "replay/image_codecs.hpp"

namespace panonav::replay::detail {
namespace {

struct JpegState {
  jpeg_error_mgr mgr;  // first, so that cinfo->err can be cast back to the whole state
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  int code;
  bool truncated;
  bool cmyk;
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

void on_jpeg_message(j_common_ptr cinfo, int level) {
  if (level >= 0) return;  // trace messages
  // At the end of its input libjpeg only warns and pads the rest of the image with grey; a file
  // cut short must fail instead of loading as a half-grey picture.
  if (cinfo->err->msg_code == JWRN_JPEG_EOF) {
    state_of(cinfo)->truncated = true;
    on_jpeg_error(cinfo);
  }
  // Other warnings (extraneous bytes before a marker, and the like) still decode correctly.
  ++cinfo->err->num_warnings;
}

// The Result built here is gone before libjpeg runs again, so no later longjmp can skip it.
bool allocate_image(JpegState* state, vision::RgbImage* image, JDIMENSION width,
                    JDIMENSION height) {
  Result<vision::RgbImage> made =
      vision::RgbImage::create(static_cast<int>(width), static_cast<int>(height));
  if (!made) {
    *state->alloc_status = made.status();
    return false;
  }
  *image = std::move(made).value();
  return true;
}

bool decode_guarded(jpeg_decompress_struct* cinfo, JpegState* state, const std::uint8_t* bytes,
                    std::size_t size, vision::RgbImage* image) {
  if (setjmp(state->jump) != 0) return false;
  jpeg_create_decompress(cinfo);
  jpeg_mem_src(cinfo, bytes, static_cast<unsigned long>(size));
  jpeg_read_header(cinfo, TRUE);
  if (cinfo->jpeg_color_space == JCS_CMYK || cinfo->jpeg_color_space == JCS_YCCK) {
    state->cmyk = true;
    return false;
  }
  cinfo->out_color_space = JCS_RGB;
  jpeg_start_decompress(cinfo);
  if (cinfo->output_components != vision::kRgbChannels) {
    std::snprintf(state->message, sizeof state->message, "decoder gave %d channels, not 3",
                  cinfo->output_components);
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

Result<vision::RgbImage> decode_jpeg(std::span<const std::uint8_t> bytes, const std::string& name) {
  jpeg_decompress_struct cinfo{};
  JpegState state{};
  Status alloc_status;
  state.alloc_status = &alloc_status;
  cinfo.err = jpeg_std_error(&state.mgr);
  state.mgr.error_exit = on_jpeg_error;
  state.mgr.emit_message = on_jpeg_message;
  vision::RgbImage image;
  const bool ok = decode_guarded(&cinfo, &state, bytes.data(), bytes.size(), &image);
  jpeg_destroy_decompress(&cinfo);
  if (ok) return image;
  if (!alloc_status.is_ok()) {
    return Status(alloc_status.code(), name + ": " + alloc_status.message());
  }
  if (state.cmyk) return unsupported(name + ": CMYK/YCCK JPEG is not supported");
  if (state.truncated) return data_loss(name + ": truncated JPEG (" + state.message + ")");
  if (state.code == JERR_BAD_PRECISION || state.code == JERR_CONVERSION_NOTIMPL) {
    return unsupported(name + ": unsupported JPEG: " + state.message);
  }
  return data_loss(name + ": corrupt JPEG: " + state.message);
}

}  // namespace panonav::replay::detail
