// SPDX-License-Identifier: Apache-2.0
#include "vision/fisheye_remap.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace panonav::vision {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Sensor images wider than this cannot be indexed by the table's 16-bit coordinates.
constexpr int kMaxSensorSide = 0xFFFE;
constexpr int kMaxPanoramaSide = 1 << 15;

struct Mat3 {
  double m[3][3];
};

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) c.m[i][j] += a.m[i][k] * b.m[k][j];
    }
  }
  return c;
}

Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
Mat3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}

// Lens 1 -> camera.
Mat3 lens1_rotation(const FisheyeCalibration& c) {
  return multiply(
      multiply(rot_y(std::numbers::pi + c.yaw_deg * kDegToRad), rot_x(c.pitch_deg * kDegToRad)),
      rot_z(c.roll_deg * kDegToRad));
}

// Camera -> lens 1 is the transpose.
Ray to_lens1(const Mat3& r, const Ray& d) {
  return {r.m[0][0] * d.x + r.m[1][0] * d.y + r.m[2][0] * d.z,
          r.m[0][1] * d.x + r.m[1][1] * d.y + r.m[2][1] * d.z,
          r.m[0][2] * d.x + r.m[1][2] * d.y + r.m[2][2] * d.z};
}

// Angle from the lens axis as a fraction of the lens's half field of view (<= 1: inside).
double reach(const FisheyeLens& lens, const Ray& d) {
  const double theta = std::atan2(std::hypot(d.x, d.y), d.z);
  return theta / (0.5 * lens.fov_deg * kDegToRad);
}

void land(const FisheyeLens& lens, const Ray& d, double fraction, double* x, double* y) {
  const double rho = std::hypot(d.x, d.y);
  const double r = lens.radius * fraction;
  if (rho == 0.0) {
    *x = lens.center_x;
    *y = lens.center_y;
    return;
  }
  *x = lens.center_x + r * d.x / rho;
  *y = lens.center_y + r * d.y / rho;
}

FisheyePoint project(const FisheyeCalibration& c, const Mat3& r1, const Ray& d) {
  const Ray d1 = to_lens1(r1, d);
  const double f0 = reach(c.lens[0], d);
  const double f1 = reach(c.lens[1], d1);
  FisheyePoint p;
  if (f0 <= f1 && f0 <= 1.0) {
    p.lens = 0;
    land(c.lens[0], d, f0, &p.x, &p.y);
  } else if (f1 < f0 && f1 <= 1.0) {
    p.lens = 1;
    land(c.lens[1], d1, f1, &p.x, &p.y);
  }
  return p;
}

}  // namespace

Ray equirect_ray(int u, int v, int width, int height) {
  const double lon = ((u + 0.5) / width - 0.5) * 2.0 * std::numbers::pi;
  const double lat = (0.5 - (v + 0.5) / height) * std::numbers::pi;
  return {std::cos(lat) * std::sin(lon), -std::sin(lat), std::cos(lat) * std::cos(lon)};
}

FisheyePoint project_to_fisheye(const FisheyeCalibration& calibration, const Ray& r) {
  return project(calibration, lens1_rotation(calibration), r);
}

Result<FisheyeRemap> FisheyeRemap::create(const FisheyeCalibration& c, int width, int height) {
  PANONAV_RETURN_IF_ERROR(validate_fisheye_calibration(c));
  if (c.image_width > kMaxSensorSide || c.image_height > kMaxSensorSide) {
    return invalid_argument("fisheye remap: sensor image wider than " +
                            std::to_string(kMaxSensorSide));
  }
  if (width <= 0 || height <= 0 || width > kMaxPanoramaSide || height > kMaxPanoramaSide) {
    return invalid_argument("fisheye remap: panorama size " + std::to_string(width) + "x" +
                            std::to_string(height) + " is not in [1, " +
                            std::to_string(kMaxPanoramaSide) + "]");
  }
  FisheyeRemap remap;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  remap.memory_ = AlignedBuffer(n * sizeof(Entry));
  if (remap.memory_.failed()) {
    return resource_exhausted("fisheye remap: out of memory for the " + std::to_string(width) +
                              "x" + std::to_string(height) + " table");
  }
  auto* table = reinterpret_cast<Entry*>(remap.memory_.data());
  const Mat3 r1 = lens1_rotation(c);
  const double max_x = c.image_width - 1.0;
  const double max_y = c.image_height - 1.0;
  std::size_t seen = 0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      Entry& e = table[static_cast<std::size_t>(v) * width + u];
      e = {kNoData, 0, 0, 0};
      const FisheyePoint p = project(c, r1, equirect_ray(u, v, width, height));
      // Samples up to half a pixel outside the outermost pixel centres still lie on the image.
      if (p.lens < 0 || p.x < -0.5 || p.y < -0.5 || p.x > max_x + 0.5 || p.y > max_y + 0.5) {
        continue;
      }
      const double x = std::clamp(p.x, 0.0, max_x);
      const double y = std::clamp(p.y, 0.0, max_y);
      // The top-left neighbour stays one short of the last column and row, so that its right
      // and lower neighbours exist; a sample on the last column gets weight 256 on them.
      const int x0 = std::min(static_cast<int>(x), c.image_width - 2);
      const int y0 = std::min(static_cast<int>(y), c.image_height - 2);
      e.x = static_cast<std::uint16_t>(x0);
      e.y = static_cast<std::uint16_t>(y0);
      e.fx = static_cast<std::uint16_t>(std::lround((x - x0) * 256.0));
      e.fy = static_cast<std::uint16_t>(std::lround((y - y0) * 256.0));
      ++seen;
    }
  }
  remap.width_ = width;
  remap.height_ = height;
  remap.sensor_width_ = c.image_width;
  remap.coverage_ = static_cast<double>(seen) / static_cast<double>(n);
  remap.table_ = table;
  return remap;
}

void FisheyeRemap::remap(const std::uint8_t* sensor, std::size_t row_stride, std::size_t pixel,
                         std::size_t channel, int v, std::uint8_t* out) const {
  const Entry* e = table_ + static_cast<std::size_t>(v) * width_;
  for (int u = 0; u < width_; ++u, ++e, out += kRgbChannels) {
    if (e->x == kNoData) {
      out[0] = out[1] = out[2] = 0;
      continue;
    }
    const std::uint8_t* p = sensor + static_cast<std::size_t>(e->y) * row_stride + e->x * pixel;
    const std::uint8_t* q = p + row_stride;
    const std::uint32_t fx = e->fx, fy = e->fy;
    const std::uint32_t w00 = (256 - fx) * (256 - fy), w10 = fx * (256 - fy);
    const std::uint32_t w01 = (256 - fx) * fy, w11 = fx * fy;  // the four sum to 65536
    for (int ch = 0; ch < kRgbChannels; ++ch, p += channel, q += channel) {
      const std::uint32_t s = w00 * p[0] + w10 * p[pixel] + w01 * q[0] + w11 * q[pixel];
      out[ch] = static_cast<std::uint8_t>((s + 32768) >> 16);
    }
  }
}

void FisheyeRemap::remap_row(ImageView sensor, int v, std::uint8_t* out) const {
  remap(sensor.data, sensor.row_stride, kRgbChannels, 1, v, out);
}

void FisheyeRemap::remap_row_planar(const std::uint8_t* sensor, std::size_t row_stride, int v,
                                    std::uint8_t* out) const {
  remap(sensor, row_stride, 1, static_cast<std::size_t>(sensor_width_), v, out);
}

}  // namespace panonav::vision
