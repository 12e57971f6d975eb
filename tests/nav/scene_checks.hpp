// SPDX-License-Identifier: Apache-2.0
// Shared helpers of the free-space tests: creating a FreeSpace and running one frame.
#pragma once

#include <gtest/gtest.h>

#include <numbers>

#include "nav/free_space.hpp"
#include "nav/room_scene.hpp"

namespace panonav::testing {

inline constexpr int kW = 512, kH = 256;

inline double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

inline nav::FreeSpace make_free_space(const nav::FreeSpaceOptions& o, int w = kW, int h = kH) {
  auto fs = nav::FreeSpace::create(o, w, h);
  EXPECT_TRUE(fs.is_ok()) << fs.status().to_string();
  return std::move(fs).value();
}

inline SectorScan run_frame(nav::FreeSpace& fs, const Maps& m) {
  SectorScan scan;
  const Status s = fs.compute(m.depth_view(), m.label_view(), scan);
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  return scan;
}

// The room most tests use: each wall at a different distance from the robot.
inline Room uneven_room() {
  Room r;
  r.front = 3.0;
  r.back = 2.0;
  r.left = 1.5;
  r.right = 2.5;
  return r;
}

}  // namespace panonav::testing
