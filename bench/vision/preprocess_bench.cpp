// SPDX-License-Identifier: Apache-2.0
// Preprocessor::process() time per frame on one thread: a 1920x960 camera frame in each pixel
// format to the 512x256 network input, against the 2 ms budget of the camera-input issue for the
// raw formats (MJPEG is reported against it too; its decode dominates). The scene is synthetic
// but camera-like: smooth shading, hard edges and sensor noise, so the JPEG is as hard to
// decode as a real frame of that quality. Prints median and p99 of the runs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "vision/preprocessor.hpp"

#if defined(PANONAV_BENCH_JPEG)
#include <jpeglib.h>
#endif

namespace {

using Clock = std::chrono::steady_clock;
using panonav::PixelFormat;
using namespace panonav::vision;

constexpr int kW = 1920, kH = 960;
constexpr double kTargetMs = 2.0;

std::vector<std::uint8_t> scene_rgb() {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kW) * kH * 3);
  unsigned seed = 12345;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      seed = seed * 1103515245u + 12345u;
      const int noise = static_cast<int>((seed >> 16) % 17) - 8;
      const bool edge = ((x / 97) + (y / 61)) % 3 == 0;
      const double shade = 0.5 + 0.5 * std::sin(x * 0.013) * std::cos(y * 0.021);
      const int base[3] = {static_cast<int>(200 * shade) + (edge ? 40 : 0),
                           static_cast<int>(160 * (1.0 - shade)) + 30,
                           edge ? 220 : static_cast<int>(90 * shade) + 20};
      for (int c = 0; c < 3; ++c) {
        rgb[(static_cast<std::size_t>(y) * kW + x) * 3 + c] =
            static_cast<std::uint8_t>(std::clamp(base[c] + noise, 0, 255));
      }
    }
  }
  return rgb;
}

// Full-range BT.601 encoding of the scene for the YUV inputs (its exact values do not matter to
// the timing; that they vary like a picture does, for the branch-free clamps, does a little).
void rgb_to_yuv(const std::uint8_t* p, int* y, int* u, int* v) {
  *y = static_cast<int>(0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]);
  *u = std::clamp(static_cast<int>(128 - 0.168736 * p[0] - 0.331264 * p[1] + 0.5 * p[2]), 0, 255);
  *v = std::clamp(static_cast<int>(128 + 0.5 * p[0] - 0.418688 * p[1] - 0.081312 * p[2]), 0, 255);
}

std::vector<std::uint8_t> to_yuyv(const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(kW) * kH * 2);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kW) * kH; i += 2) {
    int y0, y1, u, v, u1, v1;
    rgb_to_yuv(&rgb[i * 3], &y0, &u, &v);
    rgb_to_yuv(&rgb[i * 3 + 3], &y1, &u1, &v1);
    out[i * 2 + 0] = static_cast<std::uint8_t>(y0);
    out[i * 2 + 1] = static_cast<std::uint8_t>(u);
    out[i * 2 + 2] = static_cast<std::uint8_t>(y1);
    out[i * 2 + 3] = static_cast<std::uint8_t>(v);
  }
  return out;
}

std::vector<std::uint8_t> to_nv12(const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(kW) * kH * 3 / 2);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      int l, u, v;
      rgb_to_yuv(&rgb[(static_cast<std::size_t>(y) * kW + x) * 3], &l, &u, &v);
      out[static_cast<std::size_t>(y) * kW + x] = static_cast<std::uint8_t>(l);
      if (y % 2 == 0 && x % 2 == 0) {
        std::uint8_t* c =
            &out[static_cast<std::size_t>(kW) * kH + static_cast<std::size_t>(y / 2) * kW + x];
        c[0] = static_cast<std::uint8_t>(u);
        c[1] = static_cast<std::uint8_t>(v);
      }
    }
  }
  return out;
}

#if defined(PANONAV_BENCH_JPEG)
// 4:2:2 at quality 85: what UVC webcams typically send for MJPEG.
std::vector<std::uint8_t> to_jpeg(const std::vector<std::uint8_t>& rgb) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &buf, &size);
  c.image_width = kW;
  c.image_height = kH;
  c.input_components = 3;
  c.in_color_space = JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, 85, TRUE);
  c.comp_info[0].h_samp_factor = 2;
  c.comp_info[0].v_samp_factor = 1;
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(&rgb[static_cast<std::size_t>(c.next_scanline) * kW * 3]);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  std::vector<std::uint8_t> out(buf, buf + size);
  jpeg_destroy_compress(&c);
  std::free(buf);
  return out;
}
#endif

struct Timing {
  double median = 0.0, p99 = 0.0;
};

Timing run(const char* name, const PreprocessOptions& o, const std::vector<std::uint8_t>& frame,
           int frames, bool against_target) {
  auto p = Preprocessor::create(o);
  if (!p) {
    std::fprintf(stderr, "%s: %s\n", name, p.status().to_string().c_str());
    return {};
  }
  std::vector<float> out(static_cast<std::size_t>(o.target_width) * o.target_height * 3);
  const MutableFloatImageView view{out.data(), o.target_width, o.target_height,
                                   static_cast<std::size_t>(o.target_width) * 3};
  std::vector<double> ms;
  for (int i = 0; i < frames + 5; ++i) {
    const auto t0 = Clock::now();
    const panonav::Status s = p->process(frame.data(), frame.size(), view);
    const auto t1 = Clock::now();
    if (!s.is_ok()) {
      std::fprintf(stderr, "%s: %s\n", name, s.to_string().c_str());
      return {};
    }
    if (i >= 5) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  Timing t{ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 99 / 100)]};
  std::printf("%-42s %-6s %7.2f MiB  median %7.3f ms  p99 %7.3f ms  %s\n", name,
              o.format == PixelFormat::kYuyv || o.format == PixelFormat::kNv12 ? p->yuv_isa() : "",
              static_cast<double>(p->allocated_bytes()) / (1 << 20), t.median, t.p99,
              against_target
                  ? (t.median <= kTargetMs ? "(<= 2 ms target: met)" : "(<= 2 ms target: MISSED)")
                  : "");
  return t;
}

PreprocessOptions opts(PixelFormat f, PreprocessFilter filter = PreprocessFilter::kAuto) {
  PreprocessOptions o;
  o.format = f;
  o.width = kW;
  o.height = kH;
  o.filter = filter;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 200;
  const std::vector<std::uint8_t> rgb = scene_rgb();
  const std::vector<std::uint8_t> yuyv = to_yuyv(rgb);
  const std::vector<std::uint8_t> nv12 = to_nv12(rgb);
  std::printf(
      "Preprocessor::process, %dx%d -> 512x256, one thread, %d frames (converter ISA;\n"
      "MiB: memory allocated by create())\n",
      kW, kH, frames);
  run("yuyv  auto (area)", opts(PixelFormat::kYuyv), yuyv, frames, true);
  run("nv12  auto (area)", opts(PixelFormat::kNv12), nv12, frames, true);
  run("rgb24 auto (area)", opts(PixelFormat::kRgb24), rgb, frames, true);
#if defined(PANONAV_BENCH_JPEG)
  const std::vector<std::uint8_t> jpeg = to_jpeg(rgb);
  run("mjpeg auto (area), q85 4:2:2", opts(PixelFormat::kMjpeg), jpeg, frames, true);
  PreprocessOptions scaled = opts(PixelFormat::kMjpeg);
  scaled.mjpeg_dct_downscale = true;
  run("mjpeg dct 1/2 + area, q85 4:2:2", scaled, jpeg, frames, true);
#else
  std::printf("mjpeg: not built (PANONAV_WITH_IMAGE_IO=OFF)\n");
#endif
  std::printf("other filters and the fisheye remap (no target):\n");
  run("yuyv  bicubic", opts(PixelFormat::kYuyv, PreprocessFilter::kBicubic), yuyv, frames, false);
  run("yuyv  bilinear", opts(PixelFormat::kYuyv, PreprocessFilter::kBilinear), yuyv, frames, false);
  run("rgb24 bicubic", opts(PixelFormat::kRgb24, PreprocessFilter::kBicubic), rgb, frames, false);
  PreprocessOptions fisheye = opts(PixelFormat::kRgb24);
  FisheyeCalibration c;
  c.image_width = kW;
  c.image_height = kH;
  c.lens[0] = {479.5, 479.5, 470.0, 190.0};
  c.lens[1] = {1439.5, 479.5, 470.0, 190.0};
  fisheye.fisheye = c;
  run("rgb24 dual fisheye -> 1024x512 -> 512x256", fisheye, rgb, frames, false);
  fisheye.format = PixelFormat::kYuyv;
  run("yuyv  dual fisheye -> 1024x512 -> 512x256", fisheye, yuyv, frames, false);
  fisheye.format = PixelFormat::kRgb24;
  fisheye.equirect_width = 1920;
  run("rgb24 dual fisheye -> 1920x960 -> 512x256", fisheye, rgb, frames, false);
  return 0;
}
