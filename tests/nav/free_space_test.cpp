// SPDX-License-Identifier: Apache-2.0
// FreeSpace against analytic scenes: ray-cast rooms and boxes of known size give exact ranges
// whatever the mount's tilt, yaw or offset; wrong labels and bad depth never open free space;
// bad inputs give an error or unknown sectors; compute() allocates nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "common/alloc_counter.hpp"
#include "nav/free_space.hpp"
#include "nav/room_scene.hpp"

namespace panonav {
namespace {

using testing::Box;
using testing::Maps;
using testing::Pose;
using testing::render;
using testing::Room;

constexpr int kW = 512, kH = 256;
constexpr double kPi = std::numbers::pi;

double deg(double d) {
  return d * kPi / 180.0;
}

// The asymmetric room most tests use: each wall at a different distance from the robot.
Room asymmetric_room() {
  Room r;
  r.front = 3.0;
  r.back = 2.0;
  r.left = 1.5;
  r.right = 2.5;
  return r;
}

// Horizontal distance from the room's origin to its boundary along azimuth az.
double wall_range(const Room& r, double az) {
  const double c = std::cos(az), s = std::sin(az);
  double best = std::numeric_limits<double>::infinity();
  if (c > 1e-12) best = std::min(best, r.front / c);
  if (c < -1e-12) best = std::min(best, r.back / -c);
  if (s > 1e-12) best = std::min(best, r.left / s);
  if (s < -1e-12) best = std::min(best, r.right / -s);
  return best;
}

int sector_of(double az, int n) {
  const int s = static_cast<int>(std::lround(az / (2 * kPi / n)));
  return ((s % n) + n) % n;
}

// The nearest wall point over the columns whose azimuth falls in each sector (level camera at
// the room's origin).
std::vector<double> nearest_wall_per_sector(const Room& room, int n) {
  std::vector<double> expect(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  for (int u = 0; u < kW; ++u) {
    const double az = kPi - 2 * kPi * (u + 0.5) / kW;
    double& e = expect[static_cast<std::size_t>(sector_of(az, n))];
    e = std::min(e, wall_range(room, az));
  }
  return expect;
}

nav::FreeSpace make(const nav::FreeSpaceOptions& o, int w = kW, int h = kH) {
  auto fs = nav::FreeSpace::create(o, w, h);
  EXPECT_TRUE(fs.is_ok()) << fs.status().to_string();
  return std::move(fs).value();
}

SectorScan run(nav::FreeSpace& fs, const Maps& m) {
  SectorScan scan;
  const Status s = fs.compute(m.depth_view(), m.label_view(), scan);
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  return scan;
}

TEST(FreeSpace, EmptyRoomGivesTheNearestWallPointOfEverySector) {
  const Room room = asymmetric_room();
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  ASSERT_EQ(scan.count, 72);
  EXPECT_FLOAT_EQ(scan.angle_increment_rad, static_cast<float>(2 * kPi / 72));

  const std::vector<double> expect = nearest_wall_per_sector(room, 72);
  for (int s = 0; s < 72; ++s) {
    EXPECT_EQ(scan.sectors[s].state, SectorState::kObstacle) << "sector " << s;
    EXPECT_NEAR(scan.sectors[s].range_m, expect[s], 1e-4 * expect[s]) << "sector " << s;
  }
  // The walls' own distances where a sector faces a wall square on.
  EXPECT_NEAR(scan.sectors[0].range_m, 3.0, 1e-3);
  EXPECT_NEAR(scan.sectors[18].range_m, 1.5, 1e-3);
  EXPECT_NEAR(scan.sectors[36].range_m, 2.0, 1e-3);
  EXPECT_NEAR(scan.sectors[54].range_m, 2.5, 1e-3);
}

TEST(FreeSpace, RobustPercentileStaysWithinTheSectorsWallRanges) {
  const Room room = asymmetric_room();
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpace fs = make(nav::FreeSpaceOptions{});  // percentile 5
  const SectorScan scan = run(fs, m);
  std::vector<double> lo(72, 1e9), hi(72, 0);
  for (int u = 0; u < kW; ++u) {
    const double az = kPi - 2 * kPi * (u + 0.5) / kW;
    const auto s = static_cast<std::size_t>(sector_of(az, 72));
    lo[s] = std::min(lo[s], wall_range(room, az));
    hi[s] = std::max(hi[s], wall_range(room, az));
  }
  for (int s = 0; s < 72; ++s) {
    EXPECT_EQ(scan.sectors[s].state, SectorState::kObstacle);
    EXPECT_GE(scan.sectors[s].range_m, lo[s] - 1e-4) << "sector " << s;
    EXPECT_LE(scan.sectors[s].range_m, hi[s] + 1e-4) << "sector " << s;
  }
}

TEST(FreeSpace, BoxAheadIsTheNearestObstacleOnlyInItsSectors) {
  Room room;  // 6 m x 6 m
  room.boxes.push_back(Box{{1.0, -0.2, 0.0}, {1.4, 0.2, 0.5}});
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  // The box's front face spans +-11.3 degrees, all of sector 0 and most of sectors 1 and 71.
  EXPECT_EQ(scan.sectors[0].state, SectorState::kObstacle);
  EXPECT_NEAR(scan.sectors[0].range_m, 1.0, 1e-3);
  EXPECT_NEAR(scan.sectors[1].range_m, 1.0 / std::cos(deg(2.5)), 2e-3);
  EXPECT_NEAR(scan.sectors[71].range_m, 1.0 / std::cos(deg(2.5)), 2e-3);
  // Beyond its edge (sector 3 starts at 12.5 degrees) the wall is back.
  EXPECT_NEAR(scan.sectors[3].range_m, 3.0 / std::cos(deg(12.5)), 0.02);
  EXPECT_NEAR(scan.sectors[36].range_m, 3.0, 1e-3);
}

TEST(FreeSpace, BoxMislabelledAsFloorStillBlocks) {
  Room room;
  room.boxes.push_back(Box{{1.0, -0.2, 0.0}, {1.4, 0.2, 0.5}, testing::kFloor});
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  EXPECT_EQ(scan.sectors[0].state, SectorState::kObstacle);
  EXPECT_NEAR(scan.sectors[0].range_m, 1.0, 1e-3);
}

TEST(FreeSpace, TiltedCameraIsCompensatedByTheMount) {
  const Room room = asymmetric_room();
  Pose pose;
  pose.pitch = deg(10);
  pose.roll = deg(-6);
  const Maps m = render(room, pose, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  o.pitch_rad = static_cast<float>(pose.pitch);
  o.roll_rad = static_cast<float>(pose.roll);
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  EXPECT_NEAR(scan.sectors[0].range_m, 3.0, 5e-3);
  EXPECT_NEAR(scan.sectors[18].range_m, 1.5, 5e-3);
  EXPECT_NEAR(scan.sectors[36].range_m, 2.0, 5e-3);
  EXPECT_NEAR(scan.sectors[54].range_m, 2.5, 5e-3);
  for (int s = 0; s < 72; ++s) EXPECT_EQ(scan.sectors[s].state, SectorState::kObstacle);

  // Told the camera is level, the tipped floor leaves the plane: it must close space, not open
  // it (some sector's obstacle comes nearer than any wall).
  nav::FreeSpace level = make(nav::FreeSpaceOptions{});
  const SectorScan wrong = run(level, m);
  float nearest = 1e9f;
  for (int s = 0; s < 72; ++s) {
    EXPECT_NE(wrong.sectors[s].state, SectorState::kFree);
    nearest = std::min(nearest, wrong.sectors[s].range_m);
  }
  EXPECT_LT(nearest, 1.4f);
}

TEST(FreeSpace, YawedAndOffsetMountReportsInTheRobotFrame) {
  const Room room = asymmetric_room();
  Pose pose;
  pose.yaw = deg(90);
  pose.x = 0.3;
  pose.y = -0.2;
  const Maps m = render(room, pose, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  o.yaw_rad = static_cast<float>(pose.yaw);
  o.offset_x_m = static_cast<float>(pose.x);
  o.offset_y_m = static_cast<float>(pose.y);
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  // Ranges are from the robot's centre (the room's origin), not from the camera.
  EXPECT_NEAR(scan.sectors[0].range_m, 3.0, 5e-3);
  EXPECT_NEAR(scan.sectors[18].range_m, 1.5, 5e-3);
  EXPECT_NEAR(scan.sectors[36].range_m, 2.0, 5e-3);
  EXPECT_NEAR(scan.sectors[54].range_m, 2.5, 5e-3);
  // Sector 9 (42.5..47.5 degrees) meets the left wall nearest at its far edge; the camera's
  // columns are 0.7 degrees apart.
  EXPECT_GE(scan.sectors[9].range_m, 1.5 / std::sin(deg(47.5)) - 1e-3);
  EXPECT_LE(scan.sectors[9].range_m, 1.5 / std::sin(deg(46.5)));
}

TEST(FreeSpace, OffsetMountWithOneOrTwoSectors) {
  Pose pose;
  pose.x = -0.25;
  pose.y = 0.1;
  const Maps m = render(asymmetric_room(), pose, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  o.offset_x_m = static_cast<float>(pose.x);
  o.offset_y_m = static_cast<float>(pose.y);
  // The nearest wall point of each sector is on the left wall (1.5 m from the robot's centre):
  // straight left for one sector and both halves of two, at the 60 degree edge of sector 0 of
  // three. Fewer than three sectors take the arctangent path, three or more the edge walk.
  const struct {
    int n, sector;
    double range;
  } cases[] = {{1, 0, 1.5}, {2, 0, 1.5}, {2, 1, 1.5}, {3, 0, 1.5 / std::sin(deg(60))}};
  for (const auto& c : cases) {
    o.sectors = c.n;
    nav::FreeSpace fs = make(o);
    const SectorScan scan = run(fs, m);
    ASSERT_EQ(scan.count, c.n);
    EXPECT_EQ(scan.sectors[c.sector].state, SectorState::kObstacle);
    EXPECT_NEAR(scan.sectors[c.sector].range_m, c.range, 0.02)
        << c.n << " sectors, sector " << c.sector;
  }
}

TEST(FreeSpace, WallsBeyondMaxRangeLeaveFreeSpaceCappedAtMaxRange) {
  Room room;
  room.front = room.back = room.left = room.right = 10.0;
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.max_range_m = 3.0f;
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  for (int s = 0; s < 72; ++s) {
    EXPECT_EQ(scan.sectors[s].state, SectorState::kFree);
    EXPECT_FLOAT_EQ(scan.sectors[s].range_m, 3.0f);
  }
}

TEST(FreeSpace, EndlessFloorIsFreeUpToTheFarthestFloorPixel) {
  Room room;
  room.walls = false;
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  o.max_range_m = 1000.0f;
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  // The lowest row above the horizon is the first one below it, half a pixel down.
  const double el = 0.5 * kPi / kH;
  const double far = 0.5 / std::tan(el);
  for (int s = 0; s < 72; ++s) {
    EXPECT_EQ(scan.sectors[s].state, SectorState::kFree);
    EXPECT_NEAR(scan.sectors[s].range_m, far, 1e-4 * far) << "sector " << s;
  }
}

TEST(FreeSpace, ObstacleSpeckleBelowTheMinimumCountIsIgnored) {
  Room room;
  room.walls = false;
  Maps m = render(room, Pose{}, kW, kH);
  // Two stray pixels on the horizon straight ahead, 1 m away.
  for (int u : {kW / 2 - 1, kW / 2}) {
    const std::size_t p = static_cast<std::size_t>(kH / 2 - 1) * kW + u;
    m.depth[p] = 1.0f;
    m.labels[p] = testing::kChair;
  }
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make(o);
  EXPECT_EQ(run(fs, m).sectors[0].state, SectorState::kFree);
  o.min_obstacle_pixels = 2;
  nav::FreeSpace strict = make(o);
  const SectorScan scan = run(strict, m);
  EXPECT_EQ(scan.sectors[0].state, SectorState::kObstacle);
  EXPECT_NEAR(scan.sectors[0].range_m, 1.0, 1e-3);
}

TEST(FreeSpace, CeilingAndPointsAboveTheRobotAreIgnored) {
  Room room = asymmetric_room();
  room.front = room.back = room.left = room.right = 20.0;
  room.ceiling = 0.8;  // low: the ceiling is seen at short range everywhere
  // A shelf floating above the robot, straight ahead.
  room.boxes.push_back(Box{{1.0, -0.5, 1.2}, {1.5, 0.5, 1.5}, testing::kWall});
  const Maps m = render(room, Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.max_range_m = 5.0f;
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  for (int s = 0; s < 72; ++s) {
    EXPECT_EQ(scan.sectors[s].state, SectorState::kFree) << "sector " << s;
    EXPECT_FLOAT_EQ(scan.sectors[s].range_m, 5.0f);
  }
}

TEST(FreeSpace, SectorCountIsConfigurable) {
  const Maps m = render(asymmetric_room(), Pose{}, kW, kH);
  nav::FreeSpaceOptions o;
  o.sectors = 4;
  o.percentile = 0.0f;
  nav::FreeSpace fs = make(o);
  const SectorScan scan = run(fs, m);
  ASSERT_EQ(scan.count, 4);
  EXPECT_FLOAT_EQ(scan.angle_increment_rad, static_cast<float>(kPi / 2));
  // Quarter sectors reach +-45 degrees, where the near left wall (1.5 m) cuts into the front
  // and back quarters: the nearest wall point is then on the left wall at the sector's edge.
  const std::vector<double> e = nearest_wall_per_sector(asymmetric_room(), 4);
  EXPECT_NEAR(e[0], 1.5 / std::sin(deg(45)), 0.03);
  for (int s = 0; s < 4; ++s) EXPECT_NEAR(scan.sectors[s].range_m, e[s], 1e-4 * e[s]);
  EXPECT_NEAR(scan.sectors[1].range_m, 1.5, 1e-3);
}

TEST(FreeSpace, InvalidDepthGivesUnknownNeverFree) {
  Room room;
  room.walls = false;
  Maps m = render(room, Pose{}, kW, kH);
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), -1.0f, 0.0f,
                       std::numeric_limits<float>::infinity()};
  for (float b : bad) {
    Maps mm = m;
    std::fill(mm.depth.begin(), mm.depth.end(), b);
    nav::FreeSpace fs = make(nav::FreeSpaceOptions{});
    const SectorScan scan = run(fs, mm);
    for (int s = 0; s < 72; ++s) {
      EXPECT_EQ(scan.sectors[s].state, SectorState::kUnknown) << "depth " << b;
    }
  }
  // Blind ahead only: the columns within +-10 degrees of forward have NaN depth.
  for (int v = 0; v < kH; ++v) {
    for (int u = kW / 2 - 14; u < kW / 2 + 14; ++u) {
      m.depth[static_cast<std::size_t>(v) * kW + u] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  nav::FreeSpace fs = make(nav::FreeSpaceOptions{});
  const SectorScan scan = run(fs, m);
  EXPECT_EQ(scan.sectors[0].state, SectorState::kUnknown);
  EXPECT_EQ(scan.sectors[1].state, SectorState::kUnknown);
  EXPECT_EQ(scan.sectors[71].state, SectorState::kUnknown);
  EXPECT_EQ(scan.sectors[36].state, SectorState::kFree);
}

TEST(FreeSpace, FloorLabelsWithoutFloorDepthAreNotFree) {
  // Every pixel says floor but the depth puts them all 2 m above the camera's floor plane.
  Maps m;
  m.width = kW;
  m.height = kH;
  m.depth.assign(static_cast<std::size_t>(kW) * kH, 0.0f);
  m.labels.assign(m.depth.size(), testing::kFloor);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) m.depth[static_cast<std::size_t>(v) * kW + u] = 30.0f;
  }
  nav::FreeSpace fs = make(nav::FreeSpaceOptions{});
  const SectorScan scan = run(fs, m);
  for (int s = 0; s < 72; ++s) EXPECT_NE(scan.sectors[s].state, SectorState::kFree);
}

TEST(FreeSpace, WrongSizesAndEmptyViewsAreErrors) {
  const Maps m = render(asymmetric_room(), Pose{}, kW, kH);
  nav::FreeSpace fs = make(nav::FreeSpaceOptions{});
  SectorScan scan;
  vision::DepthView small = m.depth_view();
  small.width = kW / 2;
  Status s = fs.compute(small, m.label_view(), scan);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("depth map is 256x256, expected 512x256"), std::string::npos)
      << s.message();
  vision::LabelView labels = m.label_view();
  labels.height = kH - 1;
  s = fs.compute(m.depth_view(), labels, scan);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("label map"), std::string::npos) << s.message();
  vision::DepthView null_depth = m.depth_view();
  null_depth.data = nullptr;
  EXPECT_EQ(fs.compute(null_depth, m.label_view(), scan).code(), StatusCode::kInvalidArgument);
  vision::DepthView narrow = m.depth_view();
  narrow.row_stride = kW - 1;
  EXPECT_EQ(fs.compute(narrow, m.label_view(), scan).code(), StatusCode::kInvalidArgument);
  nav::FreeSpace never_created;
  EXPECT_EQ(never_created.compute(m.depth_view(), m.label_view(), scan).code(),
            StatusCode::kFailedPrecondition);
}

TEST(FreeSpace, BadOptionsAndSizesAreRefusedByName) {
  auto refused = [](nav::FreeSpaceOptions o, const char* word, int w = kW, int h = kH) {
    auto fs = nav::FreeSpace::create(o, w, h);
    ASSERT_FALSE(fs.is_ok());
    EXPECT_EQ(fs.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(fs.status().message().find(word), std::string::npos) << fs.status().message();
  };
  nav::FreeSpaceOptions o;
  o.sectors = 0;
  refused(o, "sectors");
  o.sectors = kMaxSectors + 1;
  refused(o, "sectors");
  o = {};
  o.percentile = 60.0f;
  refused(o, "percentile");
  o = {};
  o.mount_height_m = std::numeric_limits<float>::quiet_NaN();
  refused(o, "finite");
  o = {};
  o.robot_height_m = 0.01f;
  refused(o, "robot_height");
  refused(nav::FreeSpaceOptions{}, "map size", 0, kH);
}

TEST(FreeSpace, DepthErrorFractionKeepsAScaledFloorFree) {
  const Room room = asymmetric_room();
  const Maps exact = render(room, Pose{}, kW, kH);
  Maps far = exact;  // every depth 20 % too long: the floor appears 10 cm below z = 0
  for (float& d : far.depth) d *= 1.2f;

  // The allowance alone, without the floor's scale fit (which would undo the 20 %).
  nav::FreeSpaceOptions strict;
  strict.depth_scale_min = strict.depth_scale_max = 1.0f;
  strict.depth_error_fraction = 0.0f;
  nav::FreeSpace fs_strict = make(strict);
  const SectorScan reference = run(fs_strict, exact);
  const SectorScan broken = run(fs_strict, far);

  nav::FreeSpaceOptions tolerant;
  tolerant.depth_scale_min = tolerant.depth_scale_max = 1.0f;
  tolerant.depth_error_fraction = 0.25f;  // 5 cm + 0.25 * 1.2 * 0.5 m = 20 cm at the nadir
  nav::FreeSpace fs_tolerant = make(tolerant);
  const SectorScan exact_tolerant = run(fs_tolerant, exact);
  const SectorScan far_tolerant = run(fs_tolerant, far);

  int near_phantoms = 0;
  for (int s = 0; s < 72; ++s) {
    ASSERT_EQ(reference.sectors[s].state, SectorState::kObstacle) << "sector " << s;
    // Without the allowance the floor under the robot becomes an obstacle close by.
    if (broken.sectors[s].range_m < 0.5f * reference.sectors[s].range_m) ++near_phantoms;
    // With it, exact depth gives the same walls, and scaled depth scaled walls.
    EXPECT_EQ(exact_tolerant.sectors[s].state, SectorState::kObstacle);
    EXPECT_NEAR(exact_tolerant.sectors[s].range_m, reference.sectors[s].range_m,
                1e-5f * reference.sectors[s].range_m);
    // Scaled depth puts the walls 20 % farther, but never beyond the pixel above where the
    // floor boundary ends (before the boundary, these were reported 1.2 times too far).
    EXPECT_EQ(far_tolerant.sectors[s].state, SectorState::kObstacle);
    EXPECT_GE(far_tolerant.sectors[s].range_m, reference.sectors[s].range_m) << "sector " << s;
    EXPECT_LE(far_tolerant.sectors[s].range_m, 1.2f * reference.sectors[s].range_m + 1e-3f)
        << "sector " << s;
    EXPECT_EQ(fs_tolerant.diagnostics().source[s], nav::SectorSource::kBoth);
  }
  EXPECT_EQ(near_phantoms, 72);
}

TEST(FreeSpace, ComputeAllocatesNothing) {
  Room room = asymmetric_room();
  Box body{{-0.2, -0.2, 0.0}, {0.2, 0.2, 0.25}, testing::kChair};
  body.body = true;
  room.boxes.push_back(body);
  Maps m = render(room, Pose{}, kW, kH).scaled(1.3f);
  // Mislabelled floor rows, so the flat bridging walk runs too.
  for (int u = 0; u < kW; ++u) {
    for (int v = kH - 60; v < kH - 55; ++v) m.labels[static_cast<std::size_t>(v) * kW + u] = 12;
  }
  nav::FreeSpaceOptions o;
  o.offset_x_m = 0.1f;      // the slower per-point path
  o.temporal_alpha = 0.5f;  // and the history copy
  o.self_mask = m.body_view();
  o.self_mask_depression_rad = 1.4f;
  o.mount_check_height_m = 0.1f;
  nav::FreeSpace fs = make(o);
  SectorScan scan;
  ASSERT_TRUE(fs.compute(m.depth_view(), m.label_view(), scan).is_ok());
  const auto before = testing::allocation_count();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(fs.compute(m.depth_view(), m.label_view(), scan).is_ok());
  }
  EXPECT_EQ(testing::allocation_count(), before);
  EXPECT_GT(fs.diagnostics().scale_pixels, 0);
  EXPECT_TRUE(fs.diagnostics().mount.fitted);
}

}  // namespace
}  // namespace panonav
