// SPDX-License-Identifier: Apache-2.0
// The pixel formats a camera or a recording can deliver. Shared by the camera backends
// (platform/), the recording format and the preprocessing (src/vision), so one frame can be
// described the same way from the driver to the network input.
#pragma once

#include <cstddef>
#include <cstdint>

namespace panonav {

enum class PixelFormat : std::uint8_t {
  kRgb24 = 1,  // R, G, B bytes per pixel, interleaved
  kYuyv = 2,   // 4:2:2 packed, Y0 U Y1 V per two pixels (V4L2_PIX_FMT_YUYV)
  kNv12 = 3,   // 4:2:0, full Y plane then interleaved U V plane at half size (V4L2_PIX_FMT_NV12)
  kMjpeg = 4,  // one JPEG image per frame, variable size (V4L2_PIX_FMT_MJPEG)
};

// "rgb24", "yuyv", "nv12", "mjpeg"; "unknown" for any other value.
const char* pixel_format_name(PixelFormat format);

// Parses the names above; false (and *format untouched) for anything else.
bool parse_pixel_format(const char* name, PixelFormat* format);

// Bytes of one frame with the given row stride (bytes of the first plane's rows; for NV12 the
// chroma plane uses the same stride); 0 for MJPEG, whose frames vary in size.
std::size_t pixel_format_frame_bytes(PixelFormat format, int width, int height,
                                     std::size_t row_stride);

}  // namespace panonav
