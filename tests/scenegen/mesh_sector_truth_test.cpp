// SPDX-License-Identifier: Apache-2.0
// The triangle sectors against the closed-form sectors of the same rooms, and hand-worked cases.
#include "mesh_sector_truth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mesh_builder.hpp"
#include "scene_generator.hpp"
#include "scene_mesh.hpp"
#include "sector_truth.hpp"

namespace panonav::scenegen {
namespace {

// Walls, boxes and wall patches are exact in both (to float32 vertex rounding).
TEST(MeshSectorTruth, MatchesTheClosedFormSectorsOfGeneratedRoomsWithoutCylinders) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Scene s = generate_scene(seed);
    s.cylinders.clear();
    const TriangleScene t = scene_to_triangles(s);
    for (int sectors : {72, 16, 3}) {
      SectorTruthOptions o;
      o.sectors = sectors;
      const auto exact = exact_sectors(s, o);
      const auto mesh = exact_mesh_sectors(t, o);
      ASSERT_EQ(mesh.size(), exact.size());
      for (std::size_t i = 0; i < exact.size(); ++i) {
        EXPECT_EQ(mesh[i].obstacle, exact[i].obstacle) << "seed " << seed << " sector " << i;
        EXPECT_NEAR(mesh[i].range_m, exact[i].range_m, 1e-5) << "seed " << seed << " sector " << i;
      }
    }
  }
}

// A circumscribed prism of n sides lies outside its cylinder by at most r (1 / cos(pi / n) - 1);
// a wedge's edge ray that grazes it can meet it earlier by up to about the side's length,
// 2 r tan(pi / n).
TEST(MeshSectorTruth, CylindersAsFinePrismsComeNoFartherAndAtMostASideNearer) {
  constexpr int kSides = 256;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const Scene s = generate_scene(seed);
    double r_max = 0.0;
    for (const Cylinder& c : s.cylinders) r_max = std::max(r_max, c.radius);
    const double slack = 2 * r_max * std::tan(std::numbers::pi / kSides) + 1e-5;
    const TriangleScene t = scene_to_triangles(s, kSides);
    SectorTruthOptions o;
    const auto exact = exact_sectors(s, o);
    const auto mesh = exact_mesh_sectors(t, o);
    for (std::size_t i = 0; i < exact.size(); ++i) {
      EXPECT_LE(mesh[i].range_m, exact[i].range_m + 1e-5) << "seed " << seed << " sector " << i;
      EXPECT_GE(mesh[i].range_m, exact[i].range_m - slack) << "seed " << seed << " sector " << i;
    }
  }
}

TriangleScene one_triangle(const V3& a, const V3& b, const V3& c) {
  TriangleScene t;
  TriangleMesh& m = t.meshes.emplace_back();
  for (const V3& v : {a, b, c}) {
    for (double x : v) m.positions.push_back(static_cast<float>(x));
  }
  m.indices = {0, 1, 2};
  m.materials = {0};
  return t;
}

TEST(MeshSectorTruth, AVerticalTriangleAheadIsAsFarAsItsNearestPointInTheBand) {
  // A wall piece 2 m ahead (x = 2) spanning y in [-1, 1], reaching from z = 0 up to z = 2 at
  // y = 0: sector 0 (forward) sees it at exactly 2 m.
  const TriangleScene t = one_triangle({2, -1, 0}, {2, 1, 0}, {2, 0, 2});
  SectorTruthOptions o;
  o.sectors = 8;  // 45-degree sectors: sector 0 covers azimuths [-22.5, 22.5)
  const auto s = exact_mesh_sectors(t, o);
  EXPECT_TRUE(s[0].obstacle);
  EXPECT_NEAR(s[0].range_m, 2.0, 1e-9);
  // Sector 1 (22.5 to 67.5 degrees, to the left): the triangle's edge at y = 1 ends at
  // azimuth atan(1 / 2) = 26.6 degrees, the wedge's edge at 22.5 meets x = 2 at 2 / cos(22.5).
  EXPECT_TRUE(s[1].obstacle);
  EXPECT_NEAR(s[1].range_m, 2.0 / std::cos(std::numbers::pi / 8), 1e-9);
  for (int i : {2, 3, 4, 5, 6}) EXPECT_FALSE(s[static_cast<std::size_t>(i)].obstacle) << i;
}

TEST(MeshSectorTruth, OnlyThePartInsideTheHeightBandCounts) {
  // A slanted triangle: its low corner 1 m ahead at z = 0, rising to z = 2 at 3 m. With the band
  // [0.05, 1.0] the part from z = 0.05 (x = 1.05) counts, the rest above 1 m does not.
  const TriangleScene t = one_triangle({1, -0.1, 0}, {1, 0.1, 0}, {3, 0, 2});
  SectorTruthOptions o;
  o.sectors = 4;
  const auto s = exact_mesh_sectors(t, o);
  EXPECT_TRUE(s[0].obstacle);
  EXPECT_NEAR(s[0].range_m, 1.05, 1e-9);
  // Wholly above the robot: ignored.
  const TriangleScene high = one_triangle({1, -1, 1.5}, {1, 1, 1.5}, {1, 0, 2.5});
  EXPECT_FALSE(exact_mesh_sectors(high, o)[0].obstacle);
}

TEST(MeshSectorTruth, TheYawTurnsSectorZeroAndNonObstaclesAreIgnored) {
  TriangleScene t = one_triangle({-1, 2, 0}, {1, 2, 0}, {0, 2, 2});  // 2 m along +y
  t.camera.yaw = std::numbers::pi / 2;                               // the robot faces +y
  SectorTruthOptions o;
  o.sectors = 4;
  auto s = exact_mesh_sectors(t, o);
  EXPECT_TRUE(s[0].obstacle);
  EXPECT_NEAR(s[0].range_m, 2.0, 1e-9);
  EXPECT_FALSE(s[2].obstacle);
  t.meshes[0].robot_body = true;
  EXPECT_FALSE(exact_mesh_sectors(t, o)[0].obstacle);
  t.meshes[0].robot_body = false;
  t.meshes[0].obstacle = false;
  EXPECT_FALSE(exact_mesh_sectors(t, o)[0].obstacle);
}

TEST(MeshSectorTruth, ARobotInsideAnObstacleHasNoFreeSector) {
  TriangleScene t;
  TriangleMesh& m = t.meshes.emplace_back();
  add_box(m, {-1, -1, 0}, {1, 1, 1}, 0);  // its bottom face holds the robot's axis
  SectorTruthOptions o;
  o.sectors = 6;
  o.min_obstacle_height_m = 0.0;
  for (const SectorTruth& s : exact_mesh_sectors(t, o)) {
    EXPECT_TRUE(s.obstacle);
    EXPECT_EQ(s.range_m, 0.0);
  }
}

}  // namespace
}  // namespace panonav::scenegen
