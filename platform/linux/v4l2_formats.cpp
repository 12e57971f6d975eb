// SPDX-License-Identifier: Apache-2.0
#include "linux/v4l2_formats.hpp"

#include <linux/videodev2.h>

#include <cerrno>

namespace panonav {
namespace {

// Bounds the enumeration: a driver that never answers EINVAL must not hang start().
constexpr std::uint32_t kMaxEnumerated = 64;

int enum_ioctl(V4l2Sys& sys, int fd, unsigned long request, void* arg) {
  int r;
  do {
    r = sys.ioctl(fd, request, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

// Appends " WxH" per discrete size, or one " WxH..WxH" for a stepwise or continuous range.
// (Built with append: GCC 12 warns falsely on `" " + std::to_string(...)` at -O3.)
void append_size(std::string* out, std::uint32_t w, std::uint32_t h) {
  out->append(std::to_string(w)).append("x").append(std::to_string(h));
}

std::string sizes_of(V4l2Sys& sys, int fd, std::uint32_t fourcc) {
  std::string out;
  for (std::uint32_t i = 0; i < kMaxEnumerated; ++i) {
    v4l2_frmsizeenum s{};
    s.index = i;
    s.pixel_format = fourcc;
    if (enum_ioctl(sys, fd, VIDIOC_ENUM_FRAMESIZES, &s) < 0) break;
    out.append(" ");
    if (s.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
      append_size(&out, s.discrete.width, s.discrete.height);
    } else {
      append_size(&out, s.stepwise.min_width, s.stepwise.min_height);
      out.append("..");
      append_size(&out, s.stepwise.max_width, s.stepwise.max_height);
      break;
    }
  }
  return out;
}

}  // namespace

std::uint32_t v4l2_fourcc_of(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRgb24:
      return V4L2_PIX_FMT_RGB24;
    case PixelFormat::kYuyv:
      return V4L2_PIX_FMT_YUYV;
    case PixelFormat::kNv12:
      return V4L2_PIX_FMT_NV12;
    case PixelFormat::kMjpeg:
      return V4L2_PIX_FMT_MJPEG;
  }
  return 0;
}

bool v4l2_fourcc_matches(PixelFormat format, std::uint32_t fourcc) {
  if (format == PixelFormat::kMjpeg && fourcc == V4L2_PIX_FMT_JPEG) return true;
  return fourcc == v4l2_fourcc_of(format);
}

std::string v4l2_fourcc_text(std::uint32_t fourcc) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xFFu);
    s += (c >= 0x20 && c < 0x7F) ? c : '?';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int v4l2_bytes_per_pixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRgb24:
      return 3;
    case PixelFormat::kYuyv:
      return 2;
    case PixelFormat::kNv12:
      return 1;
    case PixelFormat::kMjpeg:
      return 0;
  }
  return 0;
}

std::string v4l2_describe_offers(V4l2Sys& sys, int fd) {
  std::string out;
  for (std::uint32_t i = 0; i < kMaxEnumerated; ++i) {
    v4l2_fmtdesc d{};
    d.index = i;
    d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (enum_ioctl(sys, fd, VIDIOC_ENUM_FMT, &d) < 0) break;
    if (!out.empty()) out += "; ";
    out += v4l2_fourcc_text(d.pixelformat) + sizes_of(sys, fd, d.pixelformat);
  }
  return out.empty() ? "nothing" : out;
}

}  // namespace panonav
