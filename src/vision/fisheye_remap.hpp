// SPDX-License-Identifier: Apache-2.0
// Dual-fisheye sensor image -> equirectangular panorama through a look-up table computed once
// from a FisheyeCalibration: for every output pixel, which lens sees it and where, as a
// bilinear sample of the sensor image.
//
// Frames. Camera: x right, y down, z forward along lens 0's optical axis. Lens 1 coordinates map
// to camera coordinates by R1 = Ry(180 deg + yaw) * Rx(pitch) * Rz(roll) (Ry turns z towards x,
// Rx turns y towards z, Rz turns x towards y). A lens's image x and y run along its own x and y.
// Equirectangular pixel (u, v) of a W x H panorama has its centre at longitude
// ((u + 0.5) / W - 0.5) * 360 deg (0 = lens 0's axis, positive to the right) and latitude
// (0.5 - (v + 0.5) / H) * 180 deg (positive up), i.e. the ray
// (cos(lat) sin(lon), -sin(lat), cos(lat) cos(lon)).
// Equidistant projection: a ray at angle theta from a lens's axis, at azimuth phi around it,
// lands at centre + radius * theta / (fov / 2) * (cos phi, sin phi), pixel (0, 0) being the
// centre of the top-left pixel. Each ray is taken from the lens whose axis it is nearer to,
// relative to that lens's half field of view; rays neither lens sees come out black.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/aligned_buffer.hpp"
#include "panonav/status.hpp"
#include "vision/fisheye_calibration.hpp"
#include "vision/image.hpp"

namespace panonav::vision {

struct Ray {
  double x = 0.0, y = 0.0, z = 0.0;
};

// The unit ray through the centre of equirectangular pixel (u, v) of a width x height panorama.
Ray equirect_ray(int u, int v, int width, int height);

struct FisheyePoint {
  int lens = -1;            // 0, 1, or -1 when neither lens sees the ray
  double x = 0.0, y = 0.0;  // sensor image pixels
};

// Where the camera-frame ray `r` (any length > 0) lands on the sensor image.
FisheyePoint project_to_fisheye(const FisheyeCalibration& calibration, const Ray& r);

class FisheyeRemap {
 public:
  FisheyeRemap() = default;
  // Builds the table for a width x height panorama (allocates it, once).
  static Result<FisheyeRemap> create(const FisheyeCalibration& calibration, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  // Fraction of panorama pixels that some lens sees.
  double coverage() const { return coverage_; }
  // Bytes of the table (8 per panorama pixel).
  std::size_t allocated_bytes() const { return memory_.size(); }

  // Writes row v (width * 3 bytes of RGB) of the panorama, sampling `sensor` (the calibration's
  // image size, RGB). Allocates nothing.
  void remap_row(ImageView sensor, int v, std::uint8_t* out) const;

  // Same, from a sensor image whose rows are planes (image_width bytes of R, then G, then B;
  // what the SIMD YUV converters write), `row_stride` bytes apart.
  void remap_row_planar(const std::uint8_t* sensor, std::size_t row_stride, int v,
                        std::uint8_t* out) const;

 private:
  // Top-left neighbour of the bilinear sample and the weights of its right and lower
  // neighbours in 1/256 (0..256); x == kNoData marks a pixel no lens sees.
  struct Entry {
    std::uint16_t x, y, fx, fy;
  };
  static constexpr std::uint16_t kNoData = 0xFFFF;

  // The sampling loop for both layouts: `pixel` bytes between neighbours, `channel` between a
  // pixel's R, G and B.
  void remap(const std::uint8_t* sensor, std::size_t row_stride, std::size_t pixel,
             std::size_t channel, int v, std::uint8_t* out) const;

  int width_ = 0;
  int height_ = 0;
  int sensor_width_ = 0;
  double coverage_ = 0.0;
  const Entry* table_ = nullptr;
  AlignedBuffer memory_;
};

}  // namespace panonav::vision
