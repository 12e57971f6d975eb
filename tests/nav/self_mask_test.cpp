// SPDX-License-Identifier: Apache-2.0
// The robot's own body: masked pixels (a mask image or a depression angle) are neither floor
// nor obstacle and the floor run starts above them; and a mask made from frames in which only
// the world changes.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "nav/scene_checks.hpp"
#include "nav/self_mask.hpp"

namespace panonav {
namespace {

using testing::Box;
using testing::kH;
using testing::kW;
using testing::make_free_space;
using testing::Maps;
using testing::Pose;
using testing::render;
using testing::run_frame;

// The robot's body, 50 x 50 cm and 30 cm high, under a camera on a 50 cm mast.
Maps room_with_body() {
  testing::Room room = testing::uneven_room();
  Box body{{-0.25, -0.25, 0.0}, {0.25, 0.25, 0.3}, testing::kChair};
  body.body = true;
  room.boxes.push_back(body);
  return render(room, Pose{}, kW, kH);
}

void expect_walls(const SectorScan& scan, const char* what) {
  EXPECT_NEAR(scan.sectors[0].range_m, 3.0, 0.01) << what;
  EXPECT_NEAR(scan.sectors[18].range_m, 1.5, 0.01) << what;
  EXPECT_NEAR(scan.sectors[36].range_m, 2.0, 0.01) << what;
  EXPECT_NEAR(scan.sectors[54].range_m, 2.5, 0.01) << what;
  for (int s = 0; s < 72; ++s) {
    EXPECT_EQ(scan.sectors[s].state, SectorState::kObstacle) << what << ", sector " << s;
    EXPECT_GT(scan.sectors[s].range_m, 1.4f) << what << ", sector " << s;
  }
}

TEST(SelfMask, BodyIsAnObstacleWithoutAMask) {
  const Maps m = room_with_body();
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make_free_space(o);
  const SectorScan scan = run_frame(fs, m);
  for (int s = 0; s < 72; ++s) EXPECT_LT(scan.sectors[s].range_m, 0.4f) << "sector " << s;
}

TEST(SelfMask, MaskImageRemovesTheBody) {
  const Maps m = room_with_body();
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  o.self_mask = m.body_view();
  nav::FreeSpace fs = make_free_space(o);
  EXPECT_EQ(fs.options().self_mask.data, nullptr);  // copied, not kept
  expect_walls(run_frame(fs, m), "mask image");
  EXPECT_NEAR(fs.diagnostics().depth_scale, 1.0f, 1e-4f);
}

TEST(SelfMask, DepressionAngleRemovesTheBody) {
  const Maps m = room_with_body();
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  // The body's top corners are 29.5 degrees below the camera's horizon.
  o.self_mask_depression_rad = static_cast<float>(testing::deg(29.0));
  nav::FreeSpace fs = make_free_space(o);
  expect_walls(run_frame(fs, m), "depression angle");
}

TEST(SelfMask, MaskedFloorIsNeitherFloorNorObstacle) {
  // An endless floor, its nadir masked: the floor evidence starts above the mask, so the scan
  // is unchanged, and a mask covering everything below the horizon leaves nothing known.
  testing::Room room;
  room.walls = false;
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.self_mask_depression_rad = static_cast<float>(testing::deg(45.0));
  nav::FreeSpace fs = make_free_space(o);
  const SectorScan scan = run_frame(fs, m);
  for (int s = 0; s < 72; ++s) EXPECT_EQ(scan.sectors[s].state, SectorState::kFree);
  std::vector<std::uint8_t> all(static_cast<std::size_t>(kW) * kH, 0);
  for (int v = kH / 2; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) all[static_cast<std::size_t>(v) * kW + u] = 1;
  }
  o.self_mask = {all.data(), kW, kH, static_cast<std::size_t>(kW)};
  nav::FreeSpace blind = make_free_space(o);
  const SectorScan none = run_frame(blind, m);
  for (int s = 0; s < 72; ++s) EXPECT_EQ(none.sectors[s].state, SectorState::kUnknown);
  EXPECT_EQ(blind.diagnostics().scale_pixels, 0);
}

TEST(SelfMask, WrongMaskSizeIsRefused) {
  std::vector<std::uint8_t> small(16, 0);
  nav::FreeSpaceOptions o;
  o.self_mask = {small.data(), 4, 4, 4};
  auto fs = nav::FreeSpace::create(o, kW, kH);
  ASSERT_FALSE(fs.is_ok());
  EXPECT_NE(fs.status().message().find("self mask is 4x4"), std::string::npos);
}

TEST(SelfMaskFromFrames, StaticPixelsAtTheNadirAreTheBody) {
  constexpr int w = 64, h = 32;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> noise(0, 255);
  std::vector<std::vector<std::uint8_t>> frames(6, std::vector<std::uint8_t>(w * h * 3));
  auto body = [](int u, int v) { return v >= 26 && u >= 20 && u < 44; };
  auto ceiling = [](int u, int v) { return v < 4 && u >= 10 && u < 30; };  // static but far
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::vector<std::uint8_t>& f = frames[i];
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        for (int c = 0; c < 3; ++c) {
          std::uint8_t& px = f[(static_cast<std::size_t>(v) * w + u) * 3 + c];
          px = body(u, v) ? 90 : ceiling(u, v) ? 200 : static_cast<std::uint8_t>(noise(rng));
        }
      }
    }
    f[(29 * w + 30) * 3] = i % 2 ? 0 : 255;  // a flicker inside the body: closed over
  }
  // One static speckle pixel in the world: opened away.
  for (auto& f : frames) f[(static_cast<std::size_t>(12) * w + 5) * 3] = 3;
  for (auto& f : frames) f[(static_cast<std::size_t>(12) * w + 5) * 3 + 1] = 3;
  for (auto& f : frames) f[(static_cast<std::size_t>(12) * w + 5) * 3 + 2] = 3;
  std::vector<vision::ImageView> views;
  for (const auto& f : frames) views.push_back({f.data(), w, h, static_cast<std::size_t>(w) * 3});
  auto mask = nav::self_mask_from_frames(std::span<const vision::ImageView>(views));
  ASSERT_TRUE(mask.is_ok()) << mask.status().to_string();
  int wrong = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      wrong += ((*mask)[static_cast<std::size_t>(v) * w + u] != 0) != body(u, v);
    }
  }
  EXPECT_EQ(wrong, 0);
  // Grey frames go the same way; fewer than two frames are refused.
  std::vector<std::vector<std::uint8_t>> grey(3, std::vector<std::uint8_t>(w * h));
  for (auto& g : grey) {
    for (int p = 0; p < w * h; ++p)
      g[p] = body(p % w, p / w) ? 50 : static_cast<std::uint8_t>(noise(rng));
  }
  std::vector<vision::GrayView> gviews;
  for (const auto& g : grey) gviews.push_back({g.data(), w, h, static_cast<std::size_t>(w)});
  auto gmask = nav::self_mask_from_frames(std::span<const vision::GrayView>(gviews));
  ASSERT_TRUE(gmask.is_ok());
  EXPECT_EQ((*gmask)[static_cast<std::size_t>(28) * w + 30], 255);
  EXPECT_EQ((*gmask)[static_cast<std::size_t>(10) * w + 30], 0);
  EXPECT_FALSE(
      nav::self_mask_from_frames(std::span<const vision::GrayView>(gviews.data(), 1)).is_ok());
}

}  // namespace
}  // namespace panonav
