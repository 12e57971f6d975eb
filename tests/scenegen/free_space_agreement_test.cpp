// SPDX-License-Identifier: Apache-2.0
// The project's pixel-based nav::FreeSpace, run on rendered scenes, against the exact sectors:
// both must use the same frames, sector numbering and height band.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "nav/free_space.hpp"
#include "ray_caster.hpp"
#include "scene.hpp"
#include "scene_generator.hpp"
#include "sector_truth.hpp"

namespace panonav::scenegen {
namespace {

SectorScan free_space_of(const Scene& s, const Panorama& p) {
  nav::FreeSpaceOptions o;
  o.mount_height_m = static_cast<float>(s.camera.position[2]);
  o.pitch_rad = static_cast<float>(s.camera.pitch);
  o.roll_rad = static_cast<float>(s.camera.roll);
  o.percentile = 0.0f;  // the nearest point, like the exact sectors
  auto fs = nav::FreeSpace::create(o, p.width, p.height);
  EXPECT_TRUE(fs.is_ok()) << fs.status().to_string();
  SectorScan scan;
  const auto w = static_cast<std::size_t>(p.width);
  const vision::DepthView depth{p.depth.data(), p.width, p.height, w};
  const vision::LabelView labels{p.labels.data(), p.width, p.height, w};
  EXPECT_TRUE(fs->compute(depth, labels, scan).is_ok());
  return scan;
}

// The JSON's sectors are written with SectorTruthOptions' defaults: they must stay those of the
// navigation code, or the ground truth would describe another robot.
TEST(FreeSpaceAgreement, DefaultsAreTheNavigationDefaults) {
  const SectorTruthOptions t;
  const nav::FreeSpaceOptions n;
  EXPECT_EQ(t.sectors, n.sectors);
  EXPECT_FLOAT_EQ(static_cast<float>(t.min_obstacle_height_m), n.min_obstacle_height_m);
  EXPECT_FLOAT_EQ(static_cast<float>(t.robot_height_m), n.robot_height_m);
  EXPECT_FLOAT_EQ(static_cast<float>(t.max_range_m), n.max_range_m);
}

TEST(FreeSpaceAgreement, EmptyRoomWallsAtTheExactDistances) {
  Camera cam;
  cam.position = {3.0, 2.0, 0.6};
  cam.yaw = 0.5;
  const Scene s = empty_room(6.0, 4.0, 2.5, cam);
  const SectorScan scan = free_space_of(s, render(s, 512, 256));
  const auto truth = exact_sectors(s, {});
  ASSERT_EQ(scan.count, 72);
  for (int i = 0; i < 72; ++i) {
    EXPECT_EQ(scan.sectors[i].state, SectorState::kObstacle) << i;
    EXPECT_GE(scan.sectors[i].range_m, truth[i].range_m - 1e-3) << i;
    EXPECT_LT(scan.sectors[i].range_m, truth[i].range_m + 0.05) << i;
  }
}

TEST(FreeSpaceAgreement, GeneratedScenesNeverNearerThanTheExactRange) {
  std::vector<double> errors;
  for (std::uint64_t seed = 20; seed < 24; ++seed) {
    const Scene s = generate_scene(seed);
    const SectorScan scan = free_space_of(s, render(s, 512, 256));
    const auto truth = exact_sectors(s, {});
    for (int i = 0; i < 72; ++i) {
      if (scan.sectors[i].state != SectorState::kObstacle) continue;
      // Pixel points are points of the geometry, so none can beat the exact nearest one.
      EXPECT_GE(scan.sectors[i].range_m, truth[i].range_m - 1e-3) << seed << " sector " << i;
      errors.push_back(scan.sectors[i].range_m - truth[i].range_m);
    }
  }
  ASSERT_GT(errors.size(), 200u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.01);  // measured: 0.15 mm
}

}  // namespace
}  // namespace panonav::scenegen
