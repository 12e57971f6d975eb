// SPDX-License-Identifier: Apache-2.0
// libjpeg reports fatal errors through error_exit, which must not return: it longjmps back to
// the setjmp in a *_guarded function, which holds nothing with a destructor, so the jump skips
// no C++ cleanup. The caller then aborts the decompressor (which rewinds the image pool) and
// turns the recorded reason into a Status.
#include "vision/mjpeg_decoder.hpp"

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

#include <jerror.h>
#include <jpeglib.h>

#include "base/aligned_buffer.hpp"
#include "vision/jpeg_arena_memory.hpp"
#include "vision/mjpeg_decoder_warnings.hpp"

namespace panonav::vision {
namespace {

// The decompressor, Huffman and quantisation tables and our source manager; a few KiB.
constexpr std::size_t kPermanentBytes = 64 * 1024;
// Fixed-size image-pool tables (derived Huffman tables, IDCT multipliers, colour-conversion and
// range-limit tables) with room to spare.
constexpr std::size_t kImageFixedBytes = 1024 * 1024;

// Progressive scans allowed in one frame; libjpeg's default progression has 10 (colour) or 6.
constexpr int kMaxScans = 100;

enum class Failure {
  kNone,
  kCorrupt,
  kTruncated,
  kWrongSize,
  kTablesOnly,
  kChannels,
  kTooManyScans
};

const std::uint8_t kFakeEoi[2] = {0xFF, JPEG_EOI};

}  // namespace

namespace detail {
struct MjpegState {
  jpeg_error_mgr err;  // first, so that cinfo->err can be cast back to the whole state
  std::jmp_buf jump;
  jpeg_source_mgr src;
  jpeg_progress_mgr progress;
  jpeg_decompress_struct cinfo;
  jpeg_memory_mgr* stock_memory = nullptr;
  detail::JpegArenaMemory memory;
  AlignedBuffer arena;
  MjpegDecoderOptions options;
  Failure failure = Failure::kNone;
  int message_code = 0;
  char message[JMSG_LENGTH_MAX];
  bool created = false;

  ~MjpegState() {
    if (!created) return;
    // The stock manager frees the blocks it allocated before ours was installed.
    cinfo.mem = stock_memory;
    jpeg_destroy_decompress(&cinfo);
  }
};
}  // namespace detail

namespace {

detail::MjpegState* state_of(j_common_ptr cinfo) {
  return reinterpret_cast<detail::MjpegState*>(cinfo->err);
}

[[noreturn]] void on_error(j_common_ptr cinfo) {
  detail::MjpegState* s = state_of(cinfo);
  (*cinfo->err->format_message)(cinfo, s->message);
  s->message_code = cinfo->err->msg_code;
  if (s->failure == Failure::kNone) s->failure = Failure::kCorrupt;
  std::longjmp(s->jump, 1);
}

// libjpeg only warns about damaged data and decodes something else in its place (grey, zeros,
// standard tables); a damaged camera frame must fail instead of reaching the network. Only the
// warnings after which the pixels cannot differ are let through (mjpeg_decoder_warnings.hpp).
void on_message(j_common_ptr cinfo, int level) {
  if (level >= 0) return;  // trace messages
  const int code = cinfo->err->msg_code;
  if (detail::jpeg_warning_is_harmless(code)) {
    ++cinfo->err->num_warnings;
    return;
  }
  if (code == JWRN_JPEG_EOF) state_of(cinfo)->failure = Failure::kTruncated;
  on_error(cinfo);
}

// Called between the iMCU rows and scans of a multi-scan frame while libjpeg buffers it: each
// scan is a pass over the whole frame, so a frame of thousands of tiny scans would stall the
// camera loop for seconds.
void on_progress(j_common_ptr cinfo) {
  detail::MjpegState* s = state_of(cinfo);
  if (reinterpret_cast<j_decompress_ptr>(cinfo)->input_scan_number > kMaxScans) {
    s->failure = Failure::kTooManyScans;
    std::longjmp(s->jump, 1);
  }
}

void src_init(j_decompress_ptr) {}
void src_term(j_decompress_ptr) {}

// The whole frame is in memory, so running dry means the frame was cut short: warn (which
// on_message makes fatal) and hand over an EOI marker, as libjpeg's own sources do.
boolean src_fill(j_decompress_ptr cinfo) {
  WARNMS(cinfo, JWRN_JPEG_EOF);
  cinfo->src->next_input_byte = kFakeEoi;
  cinfo->src->bytes_in_buffer = sizeof kFakeEoi;
  return TRUE;
}

void src_skip(j_decompress_ptr cinfo, long count) {
  if (count <= 0) return;
  jpeg_source_mgr* src = cinfo->src;
  const auto n = static_cast<std::size_t>(count);
  if (n > src->bytes_in_buffer) {
    src->bytes_in_buffer = 0;
    src_fill(cinfo);
    return;
  }
  src->next_input_byte += n;
  src->bytes_in_buffer -= n;
}

bool create_guarded(detail::MjpegState* s) {
  if (setjmp(s->jump) != 0) return false;
  jpeg_create_decompress(&s->cinfo);
  s->created = true;
  return true;
}

bool decode_guarded(detail::MjpegState* s, const std::uint8_t* data, std::size_t bytes,
                    MutableImageView dst) {
  if (setjmp(s->jump) != 0) return false;
  jpeg_decompress_struct* cinfo = &s->cinfo;
  s->src.next_input_byte = data;
  s->src.bytes_in_buffer = bytes;
  if (jpeg_read_header(cinfo, TRUE) != JPEG_HEADER_OK) {
    s->failure = Failure::kTablesOnly;
    return false;
  }
  if (cinfo->image_width != static_cast<JDIMENSION>(s->options.width) ||
      cinfo->image_height != static_cast<JDIMENSION>(s->options.height)) {
    s->failure = Failure::kWrongSize;
    std::snprintf(s->message, sizeof s->message, "%ux%u", cinfo->image_width, cinfo->image_height);
    return false;
  }
  cinfo->out_color_space = JCS_RGB;
  cinfo->scale_num = 1;
  cinfo->scale_denom = static_cast<unsigned>(s->options.scale_denom);
  jpeg_start_decompress(cinfo);
  if (cinfo->output_width != static_cast<JDIMENSION>(dst.width) ||
      cinfo->output_height != static_cast<JDIMENSION>(dst.height)) {
    s->failure = Failure::kWrongSize;  // cannot happen for a frame of the right size
    std::snprintf(s->message, sizeof s->message, "%ux%u after scaling", cinfo->output_width,
                  cinfo->output_height);
    return false;
  }
  if (cinfo->output_components != kRgbChannels) {
    s->failure = Failure::kChannels;
    std::snprintf(s->message, sizeof s->message, "%d", cinfo->output_components);
    return false;
  }
  while (cinfo->output_scanline < cinfo->output_height) {
    JSAMPROW rows[16];
    const JDIMENSION left = cinfo->output_height - cinfo->output_scanline;
    const JDIMENSION n = left < 16 ? left : 16;
    for (JDIMENSION i = 0; i < n; ++i)
      rows[i] = dst.row(static_cast<int>(cinfo->output_scanline + i));
    jpeg_read_scanlines(cinfo, rows, n);
  }
  // Reads up to EOI, so a frame missing only its last bytes is still reported as truncated.
  jpeg_finish_decompress(cinfo);
  return true;
}

}  // namespace

MjpegDecoder::MjpegDecoder() = default;
MjpegDecoder::~MjpegDecoder() = default;
MjpegDecoder::MjpegDecoder(MjpegDecoder&&) noexcept = default;
MjpegDecoder& MjpegDecoder::operator=(MjpegDecoder&&) noexcept = default;

bool MjpegDecoder::available() {
  return true;
}

std::size_t MjpegDecoder::arena_bytes(const MjpegDecoderOptions& o) {
  // Single-scan decoding keeps a few MCU rows per component: at most 4 x 16 rows of the padded
  // width for each of up to 4 components, plus the upsampler's rows; 256 bytes per column
  // covers that.
  const std::size_t padded_w = align_up(static_cast<std::size_t>(o.width) + 64, 64);
  std::size_t bytes = kPermanentBytes + kImageFixedBytes + 256 * padded_w;
  if (o.allow_progressive) {
    // One JBLOCK (128 bytes) per 8 x 8 block of each of 3 full-resolution components, rows
    // padded to two MCUs, plus the row pointers.
    const std::size_t bw = (static_cast<std::size_t>(o.width) + 31) / 8;
    const std::size_t bh = (static_cast<std::size_t>(o.height) + 31) / 8;
    bytes += 3 * (bh * align_up(bw * sizeof(JBLOCK), 64) + bh * sizeof(void*) + 256);
  }
  return bytes;
}

Result<MjpegDecoder> MjpegDecoder::create(const MjpegDecoderOptions& options) {
  if (options.width <= 0 || options.height <= 0 || options.width > JPEG_MAX_DIMENSION ||
      options.height > JPEG_MAX_DIMENSION) {
    return invalid_argument("MJPEG decoder: frame size " + std::to_string(options.width) + "x" +
                            std::to_string(options.height) + " is outside [1, " +
                            std::to_string(JPEG_MAX_DIMENSION) + "]");
  }
  const int denom = options.scale_denom;
  if (denom != 1 && denom != 2 && denom != 4 && denom != 8) {
    return invalid_argument("MJPEG decoder: scale_denom " + std::to_string(denom) +
                            " is not 1, 2, 4 or 8");
  }
  MjpegDecoder d;
  d.state_ = std::make_unique<detail::MjpegState>();
  detail::MjpegState* s = d.state_.get();
  s->options = options;
  const std::size_t bytes = arena_bytes(options);
  s->arena = AlignedBuffer(bytes);
  if (s->arena.failed()) {
    return resource_exhausted("MJPEG decoder: out of memory for a " + std::to_string(bytes) +
                              "-byte arena");
  }
  s->cinfo.err = jpeg_std_error(&s->err);
  s->err.error_exit = on_error;
  s->err.emit_message = on_message;
  if (!create_guarded(s)) return internal_error(std::string("MJPEG decoder: ") + s->message);
  s->stock_memory = s->cinfo.mem;
  detail::init_jpeg_arena_memory(&s->memory, reinterpret_cast<unsigned char*>(s->arena.data()),
                                 bytes, kPermanentBytes);
  s->cinfo.mem = &s->memory.pub;
  s->src.init_source = src_init;
  s->src.fill_input_buffer = src_fill;
  s->src.skip_input_data = src_skip;
  s->src.resync_to_restart = jpeg_resync_to_restart;
  s->src.term_source = src_term;
  s->cinfo.src = &s->src;
  s->progress = {};
  s->progress.progress_monitor = on_progress;
  s->cinfo.progress = &s->progress;
  return d;
}

Status MjpegDecoder::decode(const std::uint8_t* data, std::size_t bytes, MutableImageView dst) {
  if (!state_) return failed_precondition("MJPEG decoder: not created");
  detail::MjpegState* s = state_.get();
  const MjpegDecoderOptions& o = s->options;
  const int ow = output_width(o), oh = output_height(o);
  if (dst.data == nullptr || dst.width != ow || dst.height != oh ||
      dst.row_stride < static_cast<std::size_t>(ow) * kRgbChannels) {
    return invalid_argument("MJPEG decoder: output view is not " + std::to_string(ow) + "x" +
                            std::to_string(oh));
  }
  if (data == nullptr || bytes < 4) {
    return data_loss("MJPEG frame of " + std::to_string(bytes) + " bytes is too short");
  }
  s->failure = Failure::kNone;
  s->memory.out_of_memory = false;
  const bool ok = decode_guarded(s, data, bytes, dst);
  if (ok) return Status::ok();
  // Back to the start state for the next frame; this also rewinds the image pool.
  jpeg_abort_decompress(&s->cinfo);
  const std::string size = std::to_string(o.width) + "x" + std::to_string(o.height);
  if (s->memory.out_of_memory) {
    return resource_exhausted("MJPEG frame needs more than the decoder's " +
                              std::to_string(s->arena.size()) +
                              "-byte arena (a progressive JPEG needs allow_progressive)");
  }
  switch (s->failure) {
    case Failure::kWrongSize:
      return invalid_argument(std::string("MJPEG frame is ") + s->message + ", expected " + size);
    case Failure::kTablesOnly:
      return data_loss("MJPEG frame holds only tables, no image");
    case Failure::kChannels:
      return unsupported(std::string("MJPEG frame decodes to ") + s->message + " channels");
    case Failure::kTruncated:
      return data_loss(std::string("truncated MJPEG frame (") + s->message + ")");
    case Failure::kTooManyScans:
      return invalid_argument("MJPEG frame has more than " + std::to_string(kMaxScans) +
                              " progressive scans");
    case Failure::kCorrupt:
    case Failure::kNone:
      break;
  }
  if (s->message_code == JERR_CONVERSION_NOTIMPL || s->message_code == JERR_BAD_PRECISION) {
    return unsupported(std::string("unsupported MJPEG frame: ") + s->message);
  }
  return data_loss(std::string("corrupt MJPEG frame: ") + s->message);
}

}  // namespace panonav::vision
