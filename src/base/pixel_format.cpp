// SPDX-License-Identifier: Apache-2.0
#include "panonav/pixel_format.hpp"

#include <cstring>
#include <initializer_list>

namespace panonav {

const char* pixel_format_name(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRgb24:
      return "rgb24";
    case PixelFormat::kYuyv:
      return "yuyv";
    case PixelFormat::kNv12:
      return "nv12";
    case PixelFormat::kMjpeg:
      return "mjpeg";
  }
  return "unknown";
}

bool parse_pixel_format(const char* name, PixelFormat* format) {
  for (PixelFormat f :
       {PixelFormat::kRgb24, PixelFormat::kYuyv, PixelFormat::kNv12, PixelFormat::kMjpeg}) {
    if (std::strcmp(name, pixel_format_name(f)) == 0) {
      *format = f;
      return true;
    }
  }
  return false;
}

std::size_t pixel_format_frame_bytes(PixelFormat format, int width, int height,
                                     std::size_t row_stride) {
  if (width <= 0 || height <= 0) return 0;
  const auto h = static_cast<std::size_t>(height);
  switch (format) {
    case PixelFormat::kRgb24:
    case PixelFormat::kYuyv:
      return row_stride * h;
    case PixelFormat::kNv12:
      return row_stride * h + row_stride * ((h + 1) / 2);
    case PixelFormat::kMjpeg:
      return 0;
  }
  return 0;
}

}  // namespace panonav
