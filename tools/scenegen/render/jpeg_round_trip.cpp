// SPDX-License-Identifier: Apache-2.0
// libjpeg's fatal errors must not return to it, so its error handler longjmps back to the one
// setjmp below. The functions between the setjmp and the jumps hold only plain C data, so the
// jump skips no destructor; the encoded bytes live in a buffer libjpeg allocates with malloc,
// freed here on every path.
#include "render/jpeg_round_trip.hpp"

#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <jpeglib.h>

namespace panonav::scenegen {
namespace {

struct ErrorState {
  jpeg_error_mgr mgr;  // first, so that cinfo->err casts back to the whole state
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void on_error(j_common_ptr cinfo) {
  auto* state = reinterpret_cast<ErrorState*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, state->message);
  std::longjmp(state->jump, 1);
}

void on_message(j_common_ptr, int) {}  // warnings of our own data carry nothing to act on

bool encode(ErrorState* state, std::uint8_t* rgb, int width, int height, int quality,
            unsigned char** out, unsigned long* size) {
  jpeg_compress_struct cinfo;
  cinfo.err = jpeg_std_error(&state->mgr);
  state->mgr.error_exit = on_error;
  state->mgr.emit_message = on_message;
  if (setjmp(state->jump) != 0) {
    jpeg_destroy_compress(&cinfo);
    return false;
  }
  jpeg_create_compress(&cinfo);
  jpeg_mem_dest(&cinfo, out, size);
  cinfo.image_width = static_cast<JDIMENSION>(width);
  cinfo.image_height = static_cast<JDIMENSION>(height);
  cinfo.input_components = 3;
  cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = rgb + static_cast<std::size_t>(cinfo.next_scanline) * width * 3;
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  return true;
}

bool decode(ErrorState* state, const unsigned char* bytes, unsigned long size, std::uint8_t* rgb,
            int width, int height) {
  jpeg_decompress_struct cinfo;
  cinfo.err = jpeg_std_error(&state->mgr);
  state->mgr.error_exit = on_error;
  state->mgr.emit_message = on_message;
  if (setjmp(state->jump) != 0) {
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, bytes, size);
  jpeg_read_header(&cinfo, TRUE);
  cinfo.out_color_space = JCS_RGB;
  jpeg_start_decompress(&cinfo);
  if (cinfo.output_width != static_cast<JDIMENSION>(width) ||
      cinfo.output_height != static_cast<JDIMENSION>(height) || cinfo.output_components != 3) {
    std::snprintf(state->message, sizeof state->message, "decoded %u x %u x %d", cinfo.output_width,
                  cinfo.output_height, cinfo.output_components);
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = rgb + static_cast<std::size_t>(cinfo.output_scanline) * width * 3;
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return true;
}

}  // namespace

Status jpeg_round_trip(std::vector<std::uint8_t>& rgb, int width, int height, int quality) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    return invalid_argument("JPEG round trip: " + std::to_string(rgb.size()) + " bytes for " +
                            std::to_string(width) + " x " + std::to_string(height) + " RGB");
  }
  if (quality < 1 || quality > 100) {
    return invalid_argument("JPEG quality " + std::to_string(quality) + " is not in 1-100");
  }
  ErrorState state{};
  unsigned char* bytes = nullptr;
  unsigned long size = 0;
  bool ok = encode(&state, rgb.data(), width, height, quality, &bytes, &size);
  if (ok) ok = decode(&state, bytes, size, rgb.data(), width, height);
  std::free(bytes);
  if (!ok) return internal_error(std::string("JPEG round trip: ") + state.message);
  return Status::ok();
}

}  // namespace panonav::scenegen
