// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes as a dual-fisheye calibration file
// (src/vision/fisheye_calibration.hpp). Beyond "no crash, no sanitizer report" it checks the
// parser's promises: every error names the file; an accepted calibration passes validation and
// survives a round trip through its own text form unchanged (so nothing is accepted loosely or
// dropped); and the remap table built from it samples only inside the sensor image.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "vision/fisheye_calibration.hpp"
#include "vision/fisheye_remap.hpp"

namespace {

constexpr std::string_view kName = "fuzz.cal";

void check(bool ok) {
  if (!ok) std::abort();
}

std::string to_text(const panonav::vision::FisheyeCalibration& c) {
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "image_width = %d\nimage_height = %d\n"
                "lens0.center_x = %.17g\nlens0.center_y = %.17g\nlens0.radius = %.17g\n"
                "lens0.fov_deg = %.17g\nlens1.center_x = %.17g\nlens1.center_y = %.17g\n"
                "lens1.radius = %.17g\nlens1.fov_deg = %.17g\nlens1.yaw_deg = %.17g\n"
                "lens1.pitch_deg = %.17g\nlens1.roll_deg = %.17g\n",
                c.image_width, c.image_height, c.lens[0].center_x, c.lens[0].center_y,
                c.lens[0].radius, c.lens[0].fov_deg, c.lens[1].center_x, c.lens[1].center_y,
                c.lens[1].radius, c.lens[1].fov_deg, c.yaw_deg, c.pitch_deg, c.roll_deg);
  return buf;
}

bool same(const panonav::vision::FisheyeCalibration& a,
          const panonav::vision::FisheyeCalibration& b) {
  bool eq = a.image_width == b.image_width && a.image_height == b.image_height &&
            a.yaw_deg == b.yaw_deg && a.pitch_deg == b.pitch_deg && a.roll_deg == b.roll_deg;
  for (int i = 0; i < 2; ++i) {
    eq = eq && a.lens[i].center_x == b.lens[i].center_x &&
         a.lens[i].center_y == b.lens[i].center_y && a.lens[i].radius == b.lens[i].radius &&
         a.lens[i].fov_deg == b.lens[i].fov_deg;
  }
  return eq;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace panonav::vision;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  panonav::Result<FisheyeCalibration> c = parse_fisheye_calibration(text, kName);
  if (!c.is_ok()) {
    check(c.status().code() == panonav::StatusCode::kInvalidArgument);
    check(c.status().message().rfind(std::string(kName) + ":", 0) == 0);
    return 0;
  }
  check(validate_fisheye_calibration(*c).is_ok());
  panonav::Result<FisheyeCalibration> again = parse_fisheye_calibration(to_text(*c), kName);
  check(again.is_ok() && same(*c, *again));

  // The table for a small panorama; on small sensor images also remap one row from a buffer
  // of exactly the sensor's size, so that ASan sees any sample outside it.
  panonav::Result<FisheyeRemap> remap = FisheyeRemap::create(*c, 16, 8);
  check(remap.is_ok());
  check(remap->coverage() >= 0.0 && remap->coverage() <= 1.0);
  const std::size_t pixels = static_cast<std::size_t>(c->image_width) * c->image_height;
  if (pixels <= 256 * 256) {
    std::vector<std::uint8_t> sensor(pixels * 3, 7);
    std::vector<std::uint8_t> row(16 * 3);
    const ImageView view{sensor.data(), c->image_width, c->image_height,
                         static_cast<std::size_t>(c->image_width) * 3};
    for (int v = 0; v < 8; ++v) {
      remap->remap_row(view, v, row.data());
      for (std::uint8_t b : row) check(b == 0 || b == 7);
    }
  }
  return 0;
}
