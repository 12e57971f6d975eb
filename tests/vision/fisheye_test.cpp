// SPDX-License-Identifier: Apache-2.0
// The dual-fisheye calibration file and the equirectangular remap against analytic cases: the
// optical axes land on the lens centres, a ray at a known angle lands at the equidistant
// radius, the relative rotation moves lens 1's axis, and a remapped image shows each lens on
// its own half of the panorama.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common/alloc_counter.hpp"
#include "vision/fisheye_calibration.hpp"
#include "vision/fisheye_remap.hpp"
#include "vision/preprocessor.hpp"
#include "vision/yuv_to_rgb.hpp"

namespace panonav::vision {
namespace {

constexpr double kPi = std::numbers::pi;

const char kGood[] =
    "# test rig\n"
    "image_width = 400\n"
    "image_height = 200\n"
    "lens0.center_x = 99.5   # centred in the left half\n"
    "lens0.center_y = 99.5\n"
    "lens0.radius = 90\n"
    "lens0.fov_deg = 180\n"
    "\n"
    "lens1.center_x = 299.5\n"
    "lens1.center_y = 99.5\n"
    "lens1.radius = 90\n"
    "lens1.fov_deg = 180\n"
    "lens1.yaw_deg = 0\n"
    "lens1.pitch_deg = 0\n"
    "  lens1.roll_deg=0  \r\n";

FisheyeCalibration good() {
  Result<FisheyeCalibration> c = parse_fisheye_calibration(kGood, "rig.txt");
  EXPECT_TRUE(c.is_ok()) << c.status().to_string();
  return c.is_ok() ? c.value() : FisheyeCalibration{};
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(FisheyeCalibration, ParsesEveryKey) {
  const FisheyeCalibration c = good();
  EXPECT_EQ(c.image_width, 400);
  EXPECT_EQ(c.image_height, 200);
  EXPECT_DOUBLE_EQ(c.lens[0].center_x, 99.5);
  EXPECT_DOUBLE_EQ(c.lens[1].center_x, 299.5);
  EXPECT_DOUBLE_EQ(c.lens[1].radius, 90.0);
  EXPECT_DOUBLE_EQ(c.lens[0].fov_deg, 180.0);
}

TEST(FisheyeCalibration, ErrorsNameTheLineAndKey) {
  struct Bad {
    std::string text;
    const char* words;
  };
  const std::string g = kGood;
  const Bad cases[] = {
      {replace(g, "lens0.radius = 90", "lens0.radius = 9O"),
       "rig.txt:6: key 'lens0.radius': '9O' is not a finite number"},
      {replace(g, "lens0.radius = 90", "lens0.radius = nan"), "rig.txt:6: key 'lens0.radius'"},
      {replace(g, "lens0.radius = 90", "lens0.radius ="), "rig.txt:6: key 'lens0.radius'"},
      {replace(g, "lens0.radius = 90", "lens0.radius = 90 91"), "rig.txt:6: key 'lens0.radius'"},
      {replace(g, "image_width = 400", "image_width = 400.5"),
       "rig.txt:2: key 'image_width': '400.5' is not an integer"},
      {replace(g, "lens0.radius = 90", "lens0.radius: 90"), "rig.txt:6: expected 'key = value'"},
      {replace(g, "lens0.radius = 90", "lens0.raduis = 90"),
       "rig.txt:6: unknown key 'lens0.raduis'"},
      {replace(g, "lens1.fov_deg = 180", "lens1.fov_deg = 180\nlens1.fov_deg = 190"),
       "rig.txt:13: key 'lens1.fov_deg' repeats line 12"},
      {replace(g, "lens1.pitch_deg = 0\n", ""), "rig.txt: key 'lens1.pitch_deg' is missing"},
      {replace(g, "lens0.fov_deg = 180", "lens0.fov_deg = 360"), "lens0.fov_deg 360"},
      {replace(g, "lens1.radius = 90", "lens1.radius = -1"), "lens1.radius"},
      {replace(g, "lens0.center_x = 99.5", "lens0.center_x = 400"), "lens0.center_x 400"},
      {replace(g, "lens1.yaw_deg = 0", "lens1.yaw_deg = 50"), "lens1.yaw_deg"},
      {replace(g, "image_height = 200", "image_height = 0"), "image size 400x0"},
      {"", "rig.txt: key 'image_width' is missing"},
  };
  for (const Bad& b : cases) {
    Result<FisheyeCalibration> c = parse_fisheye_calibration(b.text, "rig.txt");
    ASSERT_FALSE(c.is_ok()) << b.words;
    EXPECT_EQ(c.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(c.status().message().find(b.words), std::string::npos)
        << "want '" << b.words << "' in '" << c.status().message() << "'";
  }
}

TEST(FisheyeCalibration, LoadNamesAMissingFile) {
  Result<FisheyeCalibration> c = load_fisheye_calibration("/nonexistent/rig.txt");
  ASSERT_FALSE(c.is_ok());
  EXPECT_EQ(c.status().code(), StatusCode::kNotFound);
  EXPECT_NE(c.status().message().find("/nonexistent/rig.txt"), std::string::npos);
}

TEST(FisheyeRemap, OpticalAxesLandOnTheLensCentres) {
  const FisheyeCalibration c = good();
  FisheyePoint p = project_to_fisheye(c, {0, 0, 1});
  EXPECT_EQ(p.lens, 0);
  EXPECT_NEAR(p.x, 99.5, 1e-9);
  EXPECT_NEAR(p.y, 99.5, 1e-9);
  p = project_to_fisheye(c, {0, 0, -2});
  EXPECT_EQ(p.lens, 1);
  EXPECT_NEAR(p.x, 299.5, 1e-9);
  EXPECT_NEAR(p.y, 99.5, 1e-9);
}

TEST(FisheyeRemap, EquidistantRadiusAndDirection) {
  const FisheyeCalibration c = good();
  // 45 degrees right of lens 0's axis: half of the 90-degree radius, to the right.
  FisheyePoint p = project_to_fisheye(c, {1, 0, 1});
  EXPECT_EQ(p.lens, 0);
  EXPECT_NEAR(p.x, 99.5 + 45.0, 1e-9);
  EXPECT_NEAR(p.y, 99.5, 1e-9);
  // 30 degrees up (y is down): a third of the radius, upwards in the image.
  p = project_to_fisheye(c, {0, -std::sin(kPi / 6), std::cos(kPi / 6)});
  EXPECT_NEAR(p.x, 99.5, 1e-9);
  EXPECT_NEAR(p.y, 99.5 - 30.0, 1e-9);
  // Lens 1 looks backwards, so the camera's right is its left: 45 degrees right of the back
  // axis lands left of lens 1's centre.
  p = project_to_fisheye(c, {-1, 0, -1});
  EXPECT_EQ(p.lens, 1);
  EXPECT_NEAR(p.x, 299.5 + 45.0, 1e-9);
  p = project_to_fisheye(c, {1, 0, -1});
  EXPECT_EQ(p.lens, 1);
  EXPECT_NEAR(p.x, 299.5 - 45.0, 1e-9);
  // Straight up: 90 degrees from both axes; lens 0 wins the tie, at its rim.
  p = project_to_fisheye(c, {0, -1, 0});
  EXPECT_EQ(p.lens, 0);
  EXPECT_NEAR(p.y, 99.5 - 90.0, 1e-9);
}

TEST(FisheyeRemap, RelativeRotationMovesLensOnesAxis) {
  FisheyeCalibration c = good();
  c.yaw_deg = 10.0;
  // Lens 1's axis is now the back direction turned 10 degrees about the vertical axis.
  const double a = kPi + 10.0 * kPi / 180.0;
  FisheyePoint p = project_to_fisheye(c, {std::sin(a), 0, std::cos(a)});
  EXPECT_EQ(p.lens, 1);
  EXPECT_NEAR(p.x, 299.5, 1e-9);
  EXPECT_NEAR(p.y, 99.5, 1e-9);
  c.yaw_deg = 0.0;
  c.roll_deg = 90.0;
  // Rolled by 90 degrees, lens 1's image x axis points along the camera's y (down).
  p = project_to_fisheye(c, {0, std::sin(kPi / 8), -std::cos(kPi / 8)});
  EXPECT_EQ(p.lens, 1);
  EXPECT_NEAR(p.x, 299.5 + 22.5, 1e-9);
  EXPECT_NEAR(p.y, 99.5, 1e-9);
}

TEST(FisheyeRemap, EquirectRaysFollowThePixelCentreConvention) {
  // 4 x 2 panorama: column centres at -135, -45, 45, 135 degrees; rows at +45 and -45.
  const Ray r = equirect_ray(2, 0, 4, 2);
  EXPECT_NEAR(r.x, std::cos(kPi / 4) * std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(r.y, -std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(r.z, std::cos(kPi / 4) * std::cos(kPi / 4), 1e-12);
}

// A sensor image whose left lens is red and right lens green, with a white dot on each optical
// centre: the panorama's centre column shows lens 0's dot, its edges lens 1's.
TEST(FisheyeRemap, PanoramaShowsEachLensOnItsHalf) {
  const FisheyeCalibration c = good();
  std::vector<std::uint8_t> sensor(400 * 200 * 3, 0);
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 400; ++x) {
      std::uint8_t* p = &sensor[(static_cast<std::size_t>(y) * 400 + x) * 3];
      p[x < 200 ? 0 : 1] = 200;
      if ((std::abs(x - 99.5) < 6 || std::abs(x - 299.5) < 6) && std::abs(y - 99.5) < 6) {
        p[0] = p[1] = p[2] = 255;
      }
    }
  }
  Result<FisheyeRemap> remap = FisheyeRemap::create(c, 64, 32);
  ASSERT_TRUE(remap.is_ok()) << remap.status().to_string();
  // Two 180-degree lenses see the whole sphere.
  EXPECT_DOUBLE_EQ(remap->coverage(), 1.0);
  const ImageView view{sensor.data(), 400, 200, 400 * 3};
  std::vector<std::uint8_t> row(64 * 3);
  const std::uint64_t before = panonav::testing::allocation_count();
  remap->remap_row(view, 16, row.data());  // latitude just below the equator
  EXPECT_EQ(panonav::testing::allocation_count(), before);
  // Columns 31 and 32 straddle longitude 0 (lens 0's axis): the white dot.
  EXPECT_EQ(row[31 * 3 + 2], 255);
  EXPECT_EQ(row[32 * 3 + 2], 255);
  // Columns 0 and 63 straddle longitude 180 (lens 1's axis).
  EXPECT_EQ(row[0 * 3 + 2], 255);
  EXPECT_EQ(row[63 * 3 + 2], 255);
  // Front half red, back half green, away from the dots.
  for (int u : {20, 40}) {
    EXPECT_EQ(row[u * 3 + 0], 200) << u;
    EXPECT_EQ(row[u * 3 + 1], 0) << u;
  }
  for (int u : {8, 56}) {
    EXPECT_EQ(row[u * 3 + 0], 0) << u;
    EXPECT_EQ(row[u * 3 + 1], 200) << u;
  }
}

TEST(FisheyeRemap, NarrowLensesLeaveAGapThatIsBlack) {
  FisheyeCalibration c = good();
  c.lens[0].fov_deg = c.lens[1].fov_deg = 120.0;
  Result<FisheyeRemap> remap = FisheyeRemap::create(c, 64, 32);
  ASSERT_TRUE(remap.is_ok());
  EXPECT_LT(remap->coverage(), 0.6);
  std::vector<std::uint8_t> sensor(400 * 200 * 3, 255);
  std::vector<std::uint8_t> row(64 * 3);
  remap->remap_row({sensor.data(), 400, 200, 1200}, 16, row.data());
  EXPECT_EQ(row[16 * 3], 0);    // longitude -90: 90 degrees from both axes, beyond 60
  EXPECT_EQ(row[32 * 3], 255);  // lens 0's axis
}

TEST(FisheyeRemap, PreprocessorRemapsThenResizes) {
  const FisheyeCalibration c = good();
  PreprocessOptions o;
  o.format = PixelFormat::kRgb24;
  o.width = 400;
  o.height = 200;
  o.target_width = 64;
  o.target_height = 32;
  o.fisheye = c;
  o.equirect_width = 128;
  Result<Preprocessor> p = Preprocessor::create(o);
  ASSERT_TRUE(p.is_ok()) << p.status().to_string();
  std::vector<std::uint8_t> sensor(400 * 200 * 3, 0);
  for (std::size_t i = 0; i < sensor.size(); i += 3) {
    const bool left = (i / 3) % 400 < 200;
    sensor[i + (left ? 0 : 1)] = 255;
  }
  std::vector<float> out(64 * 32 * 3);
  ASSERT_TRUE(p->process(sensor.data(), sensor.size(), {out.data(), 64, 32, 64 * 3}).is_ok());
  // Centre: red (lens 0); left edge: green (lens 1).
  EXPECT_NEAR(out[(16 * 64 + 32) * 3 + 0], 1.0f, 1e-6);
  EXPECT_NEAR(out[(16 * 64 + 32) * 3 + 1], 0.0f, 1e-6);
  EXPECT_NEAR(out[(16 * 64 + 2) * 3 + 1], 1.0f, 1e-6);
  // The calibration must be for the frame's size.
  o.width = 402;
  EXPECT_FALSE(Preprocessor::create(o).is_ok());
}

// A YUV frame takes the planar route (SIMD conversion of the whole frame, remap from planes);
// it must give exactly what the RGB24 route gives on the same frame converted by the
// interleaved scalar reference.
TEST(FisheyeRemap, YuvFramesRemapLikeTheirRgbConversion) {
  const FisheyeCalibration c = good();
  std::vector<std::uint8_t> yuyv(400 * 200 * 2), nv12(400 * 300);
  unsigned seed = 3;
  for (auto* v : {&yuyv, &nv12}) {
    for (auto& b : *v) {
      seed = seed * 1664525u + 1013904223u;
      b = static_cast<std::uint8_t>(seed >> 24);
    }
  }
  const YuvCoefficients k = yuv_coefficients(YuvRange::kLimited);
  for (PixelFormat f : {PixelFormat::kYuyv, PixelFormat::kNv12}) {
    SCOPED_TRACE(pixel_format_name(f));
    std::vector<std::uint8_t> rgb(400 * 200 * 3);
    for (int y = 0; y < 200; ++y) {
      if (f == PixelFormat::kYuyv) {
        yuyv_row_to_rgb(&yuyv[y * 800], 400, k, &rgb[y * 1200]);
      } else {
        nv12_row_to_rgb(&nv12[y * 400], &nv12[400 * 200 + (y / 2) * 400], 400, k, &rgb[y * 1200]);
      }
    }
    PreprocessOptions o;
    o.width = 400;
    o.height = 200;
    o.target_width = 96;
    o.target_height = 48;
    o.fisheye = c;
    o.format = PixelFormat::kRgb24;
    Result<Preprocessor> want_p = Preprocessor::create(o);
    o.format = f;
    Result<Preprocessor> got_p = Preprocessor::create(o);
    ASSERT_TRUE(want_p.is_ok() && got_p.is_ok());
    std::vector<float> want(96 * 48 * 3), got(96 * 48 * 3);
    ASSERT_TRUE(want_p->process(rgb.data(), rgb.size(), {want.data(), 96, 48, 288}).is_ok());
    const std::vector<std::uint8_t>& frame = f == PixelFormat::kYuyv ? yuyv : nv12;
    ASSERT_TRUE(got_p->process(frame.data(), frame.size(), {got.data(), 96, 48, 288}).is_ok());
    EXPECT_EQ(got, want);
  }
}

}  // namespace
}  // namespace panonav::vision
