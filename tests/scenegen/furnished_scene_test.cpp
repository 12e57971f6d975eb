// SPDX-License-Identifier: Apache-2.0
// Furnished rooms from the installed Sweet Home 3D catalogues (scripts/install-deps.sh --assets):
// fixed by the seed, the robot's spot clear, the camera where the generator promises, every
// room kind and the furniture classes turning up, and a rendered frame whose labels and depth
// agree with the scene's own geometry.
#include "furnished_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <set>

#include "mesh_sector_truth.hpp"
#include "photoreal_writer.hpp"

namespace panonav::scenegen {
namespace {

const AssetLibrary& library() {
  static const auto lib = AssetLibrary::open(default_asset_paths());
  EXPECT_TRUE(lib.is_ok()) << lib.status().to_string();
  return *lib;
}

TEST(FurnishedScene, TheSameSeedGivesTheSameRoomAndItsJson) {
  auto a = furnished_scene(library(), 7);
  auto b = furnished_scene(library(), 7);
  ASSERT_TRUE(a.is_ok()) << a.status().to_string();
  ASSERT_TRUE(b.is_ok());
  ASSERT_EQ(a->scene.meshes.size(), b->scene.meshes.size());
  for (std::size_t i = 0; i < a->scene.meshes.size(); ++i) {
    const auto& pa = a->scene.meshes[i].positions;
    const auto& pb = b->scene.meshes[i].positions;
    ASSERT_EQ(pa.size(), pb.size());
    EXPECT_EQ(0, std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(float))) << i;
  }
  const SectorTruthOptions o;
  EXPECT_EQ(photoreal_scene_json(*a, 256, 128, o, exact_mesh_sectors(a->scene, o)),
            photoreal_scene_json(*b, 256, 128, o, exact_mesh_sectors(b->scene, o)));
  auto c = furnished_scene(library(), 8);
  ASSERT_TRUE(c.is_ok());
  EXPECT_NE(c->scene.camera.position, a->scene.camera.position);
}

TEST(FurnishedScene, TheRobotStandsClearWithItsCameraWhereThePlanSays) {
  std::set<int> kinds;
  std::set<int> labels;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    auto fs = furnished_scene(library(), seed);
    ASSERT_TRUE(fs.is_ok()) << "seed " << seed << ": " << fs.status().to_string();
    kinds.insert(static_cast<int>(fs->plan.kind));
    const Camera& c = fs->scene.camera;
    EXPECT_GE(c.position[2], 0.2);
    EXPECT_LE(c.position[2], 1.6);
    EXPECT_LE(std::abs(c.pitch), 6.0 * std::numbers::pi / 180 + 1e-12);
    EXPECT_LE(std::abs(c.roll), 6.0 * std::numbers::pi / 180 + 1e-12);
    // Nothing within 0.3 m of the robot's axis in any direction (the keep-clear disc), measured
    // on the triangles themselves, not on the placer's footprints.
    SectorTruthOptions o;
    o.robot_height_m = 2.0;
    for (const SectorTruth& s : exact_mesh_sectors(fs->scene, o)) {
      EXPECT_GE(s.range_m, 0.3 - 1e-6) << "seed " << seed;
    }
    for (const TriangleMesh& m : fs->scene.meshes) {
      labels.insert(m.label);
      EXPECT_EQ(m.indices.size() % 3, 0u);
      EXPECT_EQ(m.materials.size() * 3, m.indices.size()) << m.name;
      for (std::uint32_t i : m.indices) ASSERT_LT(3 * std::size_t{i} + 2, m.positions.size());
      for (std::uint16_t k : m.materials) ASSERT_LT(k, fs->scene.materials.size());
    }
    EXPECT_FALSE(fs->scene.lights.empty()) << "seed " << seed;
  }
  EXPECT_EQ(kinds.size(), static_cast<std::size_t>(kRoomKinds));
  for (Label l : {kFloor, kCeiling, kWall, kDoor, kWindow, kChair, kTable, kSofa, kBookcase,
                  kClutter, kBoard}) {
    EXPECT_TRUE(labels.count(l)) << "no " << label_name(l) << " in 30 rooms";
  }
}

// The sector truth skips meshes and triangles that lie behind what it has found, nearest mesh
// first; none of that may change the answer: the same triangles in reverse order, each its own
// mesh, give the same sectors bit for bit.
TEST(FurnishedScene, SectorsDoNotDependOnHowTheTrianglesAreGrouped) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto fs = furnished_scene(library(), seed);
    ASSERT_TRUE(fs.is_ok());
    TriangleScene split;
    split.camera = fs->scene.camera;
    for (auto m = fs->scene.meshes.rbegin(); m != fs->scene.meshes.rend(); ++m) {
      for (std::size_t t = m->indices.size(); t >= 3; t -= 3) {
        TriangleMesh& one = split.meshes.emplace_back();
        one.obstacle = m->obstacle;
        one.robot_body = m->robot_body;
        for (std::size_t k = t - 3; k < t; ++k) {
          for (int c = 0; c < 3; ++c) one.positions.push_back(m->positions[3 * m->indices[k] + c]);
        }
        one.indices = {0, 1, 2};
        one.materials = {0};
      }
    }
    const SectorTruthOptions o;
    const auto a = exact_mesh_sectors(fs->scene, o);
    const auto b = exact_mesh_sectors(split, o);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].obstacle, b[i].obstacle) << "seed " << seed << " sector " << i;
      EXPECT_EQ(a[i].range_m, b[i].range_m) << "seed " << seed << " sector " << i;
    }
  }
}

TEST(FurnishedScene, ARenderedFrameShowsFloorBelowAndCeilingAboveAtTheirHeights) {
  auto dev = EmbreeDevice::create();
  ASSERT_TRUE(dev.is_ok());
  PhotorealOptions o;
  o.width = 128;
  o.height = 64;
  auto f = make_photoreal_frame(*dev, library(), 3, o);
  ASSERT_TRUE(f.is_ok()) << f.status().to_string();
  const Camera& c = f->scene.scene.camera;
  const int w = o.width, h = o.height;
  // The bottom and top rows: floor (or the robot) below, ceiling (or a lamp, beam) above.
  int floor_px = 0, ceiling_px = 0;
  for (int u = 0; u < w; ++u) {
    floor_px += f->pano.labels[static_cast<std::size_t>((h - 1) * w + u)] == kFloor;
    ceiling_px += f->pano.labels[static_cast<std::size_t>(u)] == kCeiling;
  }
  EXPECT_GT(floor_px + ceiling_px, w / 2);
  // A floor pixel's depth times the sine of its depression is the camera height (tilt aside,
  // within 6 degrees: checked on pixels 45 degrees or more below the horizon, where 6 degrees
  // change the sine by under 11 %).
  int checked = 0;
  for (int v = h * 3 / 4; v < h; ++v) {
    const double depression = std::numbers::pi * (v + 0.5) / h - std::numbers::pi / 2;
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v * w + u);
      if (f->pano.labels[i] != kFloor) continue;
      const double implied = f->pano.depth[i] * std::sin(depression);
      EXPECT_NEAR(implied, c.position[2], 0.12 * c.position[2] + 0.02) << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace panonav::scenegen
