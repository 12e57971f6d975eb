// SPDX-License-Identifier: Apache-2.0
// FreeSpace's floor boundary, depth scale and fusion against analytic rooms: a model whose
// depth is 30 % off gives the sectors of exact depth, tilted mounts still range correctly, a
// mislabelled patch on the floor is no obstacle, a doorway reads farther, and where the
// boundary and depth disagree the sector is unknown, never free.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nav/scene_checks.hpp"

namespace panonav {
namespace {

using testing::Box;
using testing::deg;
using testing::kH;
using testing::kW;
using testing::make_free_space;
using testing::Maps;
using testing::Pose;
using testing::render;
using testing::Room;
using testing::run_frame;

void expect_same_sectors(const SectorScan& got, const SectorScan& want, float rel,
                         const char* what) {
  ASSERT_EQ(got.count, want.count);
  for (int s = 0; s < got.count; ++s) {
    EXPECT_EQ(got.sectors[s].state, want.sectors[s].state) << what << ", sector " << s;
    EXPECT_NEAR(got.sectors[s].range_m, want.sectors[s].range_m,
                rel * want.sectors[s].range_m + 1e-3f)
        << what << ", sector " << s;
  }
}

TEST(FreeSpaceScale, DepthThirtyPercentOffGivesTheSameSectors) {
  Room room = testing::uneven_room();
  room.boxes.push_back(Box{{1.0, -0.2, 0.0}, {1.4, 0.2, 0.4}});
  const Maps exact = render(room, Pose{}, kW, kH);
  nav::FreeSpace fs = make_free_space(nav::FreeSpaceOptions{});
  const SectorScan want = run_frame(fs, exact);
  EXPECT_NEAR(fs.diagnostics().depth_scale, 1.0f, 1e-4f);
  EXPECT_LT(fs.diagnostics().scale_residual, 1e-4f);
  EXPECT_GT(fs.diagnostics().scale_pixels, 1000);
  for (float f : {0.7f, 1.3f}) {
    nav::FreeSpace other = make_free_space(nav::FreeSpaceOptions{});
    const SectorScan got = run_frame(other, exact.scaled(f));
    EXPECT_NEAR(other.diagnostics().depth_scale_raw, 1.0f / f, 1e-3f);
    EXPECT_NEAR(other.diagnostics().depth_scale, 1.0f / f, 1e-3f);
    expect_same_sectors(got, want, 2e-3f, f < 1 ? "depth x0.7" : "depth x1.3");
  }
  // Without the fit (bounds [1, 1]) the same model's floor turns into near obstacles.
  nav::FreeSpaceOptions off;
  off.depth_scale_min = off.depth_scale_max = 1.0f;
  nav::FreeSpace unfitted = make_free_space(off);
  const SectorScan wrong = run_frame(unfitted, exact.scaled(0.7f));
  int near = 0;
  for (int s = 0; s < 72; ++s)
    near += wrong.sectors[s].state != want.sectors[s].state ||
            wrong.sectors[s].range_m < 0.9f * want.sectors[s].range_m;
  EXPECT_GT(near, 36);
}

TEST(FreeSpaceScale, BoundedAndSmoothedAcrossFramesInLogSpace) {
  const Maps exact = render(testing::uneven_room(), Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.depth_scale_alpha = 0.5f;
  o.depth_scale_max = 2.0f;
  nav::FreeSpace fs = make_free_space(o);
  run_frame(fs, exact);
  EXPECT_NEAR(fs.diagnostics().depth_scale, 1.0f, 1e-4f);
  run_frame(fs, exact.scaled(0.25f));  // raw fit 4, bounded to 2, half way in log: sqrt(2)
  EXPECT_NEAR(fs.diagnostics().depth_scale_raw, 4.0f, 1e-2f);
  EXPECT_NEAR(fs.diagnostics().depth_scale, std::sqrt(2.0f), 1e-3f);
  fs.reset_history();
  run_frame(fs, exact.scaled(0.25f));
  EXPECT_NEAR(fs.diagnostics().depth_scale, 2.0f, 1e-3f);
  // A frame without floor keeps the scale.
  Maps blind = exact;
  for (auto& l : blind.labels) l = testing::kWall;
  run_frame(fs, blind);
  EXPECT_TRUE(std::isnan(fs.diagnostics().depth_scale_raw));
  EXPECT_NEAR(fs.diagnostics().depth_scale, 2.0f, 1e-3f);
}

TEST(FreeSpaceScale, TiltedMountsRangeCorrectlyWithScaledDepth) {
  const Room room = testing::uneven_room();
  for (const auto& [roll, pitch] : {std::pair{3.0, -4.0}, std::pair{-5.0, 2.0}}) {
    Pose pose;
    pose.roll = deg(roll);
    pose.pitch = deg(pitch);
    const Maps m = render(room, pose, kW, kH).scaled(1.3f);
    nav::FreeSpaceOptions o;
    o.percentile = 0.0f;
    o.roll_rad = static_cast<float>(pose.roll);
    o.pitch_rad = static_cast<float>(pose.pitch);
    nav::FreeSpace fs = make_free_space(o);
    const SectorScan scan = run_frame(fs, m);
    EXPECT_NEAR(fs.diagnostics().depth_scale, 1.0f / 1.3f, 1e-3f);
    EXPECT_NEAR(scan.sectors[0].range_m, 3.0, 0.01);
    EXPECT_NEAR(scan.sectors[18].range_m, 1.5, 0.01);
    EXPECT_NEAR(scan.sectors[36].range_m, 2.0, 0.01);
    EXPECT_NEAR(scan.sectors[54].range_m, 2.5, 0.01);
    for (int s = 0; s < 72; ++s) {
      EXPECT_EQ(scan.sectors[s].state, SectorState::kObstacle) << "sector " << s;
      EXPECT_EQ(fs.diagnostics().source[s], nav::SectorSource::kBoth) << "sector " << s;
    }
  }
}

TEST(FreeSpaceBoundary, MislabelledFloorPatchIsNoPhantomObstacle) {
  const Room room = testing::uneven_room();
  Maps m = render(room, Pose{}, kW, kH);
  // A 30 x 30 cm patch of floor 1.0..1.3 m ahead labelled wall (a rug the model got wrong):
  // 5 rows tall, more than the unconditional gap.
  int patch = 0;
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      double d[3];
      testing::camera_ray(u, v, kW, kH, d);
      if (d[2] >= 0) continue;
      const double t = 0.5 / -d[2];
      const double x = t * d[0], y = t * d[1];
      if (x >= 1.0 && x <= 1.3 && std::fabs(y) <= 0.15) {
        m.labels[static_cast<std::size_t>(v) * kW + u] = testing::kWall;
        ++patch;
      }
    }
  }
  ASSERT_GT(patch, 20);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make_free_space(o);
  const SectorScan scan = run_frame(fs, m);
  EXPECT_EQ(scan.sectors[0].state, SectorState::kObstacle);
  EXPECT_NEAR(scan.sectors[0].range_m, 3.0, 1e-3);
  EXPECT_GT(fs.diagnostics().boundary_m[0], 2.5f);
  // Labels alone (no flat bridging) stop at the patch: the floor then ends at 1 m, 3 times
  // short of the wall depth sees. They disagree: the nearer, 1 m, is sent (never free), or
  // with every disagreement unknown (unknown_ratio = disagreement_ratio), unknown.
  o.boundary_bridge_px = o.boundary_gap_px;
  nav::FreeSpace labels_only = make_free_space(o);
  const SectorScan cut = run_frame(labels_only, m);
  EXPECT_EQ(cut.sectors[0].state, SectorState::kObstacle);
  EXPECT_NEAR(cut.sectors[0].range_m, 1.0, 0.05);
  EXPECT_EQ(labels_only.diagnostics().source[0], nav::SectorSource::kDisagree);
  EXPECT_LT(labels_only.diagnostics().boundary_m[0], 1.1f);
  o.unknown_ratio = o.disagreement_ratio;
  nav::FreeSpace strict = make_free_space(o);
  EXPECT_EQ(run_frame(strict, m).sectors[0].state, SectorState::kUnknown);
  EXPECT_EQ(strict.diagnostics().source[0], nav::SectorSource::kDisagree);
}

TEST(FreeSpaceBoundary, IsolatedMislabelledPixelsAreCrossed) {
  Maps m = render(testing::uneven_room(), Pose{}, kW, kH);
  // Speckle: every 7th floor pixel of every 5th column labelled chair, depth left on the floor.
  for (int v = kH / 2; v < kH; v += 7) {
    for (int u = 0; u < kW; u += 5)
      m.labels[static_cast<std::size_t>(v) * kW + u] = testing::kChair;
  }
  nav::FreeSpaceOptions o;
  o.boundary_bridge_px = o.boundary_gap_px;  // labels alone
  nav::FreeSpace fs = make_free_space(o);
  const SectorScan scan = run_frame(fs, m);
  for (int s = 0; s < 72; ++s) {
    EXPECT_EQ(fs.diagnostics().source[s], nav::SectorSource::kBoth) << "sector " << s;
    EXPECT_GT(scan.sectors[s].range_m, 1.4f) << "sector " << s;
  }
}

TEST(FreeSpaceBoundary, DoorwayReadsFartherThanTheWall) {
  // A front wall 3 m ahead with a 1.2 m wide, 2 m high doorway into a corridor 6 m long; the
  // floor continues through it. Walls are boxes (no ceiling).
  Room room;
  room.walls = false;
  auto wall = [&](double x0, double y0, double x1, double y1, double z1) {
    room.boxes.push_back(Box{{x0, y0, 0.0}, {x1, y1, z1}, testing::kWall});
  };
  wall(3.0, -10.0, 3.2, -0.6, 2.5);  // right of the door
  wall(3.0, 0.6, 3.2, 10.0, 2.5);    // left of it
  wall(3.0, -0.6, 3.2, 0.6, 2.5);    // lintel placeholder, replaced below
  room.boxes.back().lo[2] = 2.0;     // above the door only
  wall(3.2, -0.8, 9.0, -0.6, 2.5);   // corridor sides
  wall(3.2, 0.6, 9.0, 0.8, 2.5);
  wall(9.0, -0.8, 9.2, 0.8, 2.5);      // corridor end
  wall(-3.2, -10.0, -3.0, 10.0, 2.5);  // behind
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make_free_space(o);
  const SectorScan scan = run_frame(fs, m);
  // Sector 0 (+-2.5 degrees) looks down the corridor to its end wall.
  EXPECT_EQ(scan.sectors[0].state, SectorState::kObstacle);
  EXPECT_NEAR(scan.sectors[0].range_m, 9.0, 0.05);
  EXPECT_GT(fs.diagnostics().boundary_m[0], 6.0f);
  // Beside the door (past its 11.3 degree half-width) the wall is back at 3 m.
  EXPECT_NEAR(scan.sectors[4].range_m, 3.0 / std::cos(deg(17.5)), 0.02);
  EXPECT_NEAR(scan.sectors[68].range_m, 3.0 / std::cos(deg(17.5)), 0.02);
  EXPECT_NEAR(scan.sectors[36].range_m, 3.0, 0.01);
}

TEST(FreeSpaceFusion, StrongDisagreementIsUnknownNeverFree) {
  // Depth 0.4 or 2.5 times the truth in a few columns puts their floor off the plane, so depth
  // sees obstacles 2 to 10 cm away where the floor boundary ends at the wall, 3 m: far beyond
  // unknown_ratio, one input has failed outright.
  const Maps exact = render(testing::uneven_room(), Pose{}, kW, kH);
  for (float f : {0.4f, 2.5f}) {
    // The columns within +-10 degrees of forward: depth f times the truth, labels exact.
    Maps m = exact;
    for (int v = 0; v < kH; ++v) {
      for (int u = kW / 2 - 14; u < kW / 2 + 14; ++u)
        m.depth[static_cast<std::size_t>(v) * kW + u] *= f;
    }
    nav::FreeSpace fs = make_free_space(nav::FreeSpaceOptions{});
    const SectorScan scan = run_frame(fs, m);
    EXPECT_NEAR(fs.diagnostics().depth_scale, 1.0f, 1e-3f) << "a minority of the floor";
    for (int s : {71, 0, 1}) {
      EXPECT_EQ(scan.sectors[s].state, SectorState::kUnknown) << "x" << f << " sector " << s;
      EXPECT_EQ(fs.diagnostics().source[s], nav::SectorSource::kDisagree);
    }
    EXPECT_EQ(scan.sectors[36].state, SectorState::kObstacle);
  }
}

TEST(FreeSpaceFusion, OpenFloorWithADepthObstacleIsAnObstacle) {
  // An endless floor (free to the horizon) with a table-like slab at 0.3..0.45 m labelled
  // floor: the labels see floor to the horizon, only depth sees the slab.
  Room room;
  room.walls = false;
  room.boxes.push_back(Box{{1.5, -0.3, 0.3}, {1.8, 0.3, 0.45}, testing::kFloor});
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make_free_space(o);
  const SectorScan scan = run_frame(fs, m);
  EXPECT_EQ(scan.sectors[0].state, SectorState::kObstacle);
  EXPECT_NEAR(scan.sectors[0].range_m, 1.5, 0.01);
  EXPECT_EQ(fs.diagnostics().source[0], nav::SectorSource::kDepth);
  EXPECT_EQ(scan.sectors[36].state, SectorState::kFree);
  EXPECT_EQ(fs.diagnostics().source[36], nav::SectorSource::kBoundary);
}

}  // namespace
}  // namespace panonav
