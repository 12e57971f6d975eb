// SPDX-License-Identifier: Apache-2.0
// JPEG encoding for the live view (codecs/image_file.hpp, encode_jpeg). libjpeg reports fatal
// errors through error_exit, which longjmps back into compress_guarded: that function holds
// nothing with a destructor, so the jump skips no C++ cleanup.
#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <cstdlib>

// jpeglib.h needs FILE and size_t declared before it.
#include <jpeglib.h>

#include "codecs/image_file.hpp"

namespace panonav::codecs {
namespace {

struct EncodeState {
  jpeg_error_mgr mgr;  // first, so that cinfo->err can be cast back to the whole state
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void on_encode_error(j_common_ptr cinfo) {
  auto* state = reinterpret_cast<EncodeState*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, state->message);
  std::longjmp(state->jump, 1);
}

// Returns false with state->message set when libjpeg failed. *bytes / *size belong to libjpeg's
// memory destination and must be freed with free() whatever the outcome.
bool compress_guarded(const vision::ImageView& image, int quality, EncodeState* state,
                      unsigned char** bytes, unsigned long* size) {
  jpeg_compress_struct cinfo;
  cinfo.err = jpeg_std_error(&state->mgr);
  state->mgr.error_exit = on_encode_error;
  if (setjmp(state->jump) != 0) {
    jpeg_destroy_compress(&cinfo);
    return false;
  }
  jpeg_create_compress(&cinfo);
  jpeg_mem_dest(&cinfo, bytes, size);
  cinfo.image_width = static_cast<JDIMENSION>(image.width);
  cinfo.image_height = static_cast<JDIMENSION>(image.height);
  cinfo.input_components = 3;
  cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.row(static_cast<int>(cinfo.next_scanline)));
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  return true;
}

}  // namespace

Status encode_jpeg(vision::ImageView image, int quality, std::vector<std::uint8_t>& out) {
  if (image.data == nullptr || image.width <= 0 || image.height <= 0 ||
      image.row_stride < static_cast<std::size_t>(image.width) * 3) {
    return invalid_argument("encode_jpeg: empty image or a row stride below width * 3");
  }
  if (quality < 1 || quality > 100) {
    return invalid_argument("encode_jpeg: quality " + std::to_string(quality) +
                            " is not in 1..100");
  }
  EncodeState state{};
  unsigned char* bytes = nullptr;
  unsigned long size = 0;
  const bool ok = compress_guarded(image, quality, &state, &bytes, &size);
  if (ok) out.assign(bytes, bytes + size);
  std::free(bytes);
  if (!ok) return internal_error(std::string("encode_jpeg: libjpeg: ") + state.message);
  return Status::ok();
}

}  // namespace panonav::codecs
