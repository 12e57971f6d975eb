// SPDX-License-Identifier: Apache-2.0
// V4L2 pixel format codes (fourcc) for panonav's PixelFormat, and a description of what a device
// offers (VIDIOC_ENUM_FMT, VIDIOC_ENUM_FRAMESIZES) for the error when a request is refused.
// Start-time only: the description allocates.
#pragma once

#include <cstdint>
#include <string>

#include "linux/v4l2_sys.hpp"
#include "panonav/pixel_format.hpp"

namespace panonav {

std::uint32_t v4l2_fourcc_of(PixelFormat format);

// True if the driver's `fourcc` delivers `format` (MJPEG also accepts V4L2_PIX_FMT_JPEG, which
// some UVC cameras report for the same stream).
bool v4l2_fourcc_matches(PixelFormat format, std::uint32_t fourcc);

// "YUYV", "MJPG", ...; unprintable bytes as '?'.
std::string v4l2_fourcc_text(std::uint32_t fourcc);

// Bytes per pixel of the first plane's rows (0 for MJPEG).
int v4l2_bytes_per_pixel(PixelFormat format);

// "YUYV 640x480 1280x720; MJPG 1920x1080", or "nothing" when the driver enumerates none.
std::string v4l2_describe_offers(V4l2Sys& sys, int fd);

}  // namespace panonav
