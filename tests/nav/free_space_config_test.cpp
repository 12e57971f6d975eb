// SPDX-License-Identifier: Apache-2.0
// The options file: every key read, degrees converted, and anything wrong refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "nav/free_space_config.hpp"

namespace panonav {
namespace {

TEST(FreeSpaceConfig, ReadsEveryKey) {
  const char* text =
      "# mast camera\n"
      "sectors = 36\n"
      "mount_height = 1.2   # metres\n"
      "roll_deg = 1.5\n"
      "pitch_deg = -90\n"
      "yaw_deg = 180\n"
      "offset_x = 0.25\n"
      "offset_y = -0.1\n"
      "\n"
      "min_obstacle_height = 0.1\n"
      "robot_height = 1.5\n"
      "floor_tolerance = 0.08\n"
      "max_range = 6\n"
      "percentile = 10\n"
      "temporal_alpha = 0.25\n"
      "min_valid_pixels = 50\n"
      "min_obstacle_pixels = 5\n"
      "min_floor_pixels = 7\n"
      "floor_label = 2\n"
      "ceiling_label = 3\n";
  auto o = nav::parse_free_space_config(text, "a.conf");
  ASSERT_TRUE(o.is_ok()) << o.status().to_string();
  EXPECT_EQ(o->sectors, 36);
  EXPECT_FLOAT_EQ(o->mount_height_m, 1.2f);
  EXPECT_NEAR(o->roll_rad, 1.5 * std::numbers::pi / 180, 1e-6);
  EXPECT_NEAR(o->pitch_rad, -std::numbers::pi / 2, 1e-6);
  EXPECT_NEAR(o->yaw_rad, std::numbers::pi, 1e-6);
  EXPECT_FLOAT_EQ(o->offset_x_m, 0.25f);
  EXPECT_FLOAT_EQ(o->offset_y_m, -0.1f);
  EXPECT_FLOAT_EQ(o->min_obstacle_height_m, 0.1f);
  EXPECT_FLOAT_EQ(o->robot_height_m, 1.5f);
  EXPECT_FLOAT_EQ(o->floor_tolerance_m, 0.08f);
  EXPECT_FLOAT_EQ(o->max_range_m, 6.0f);
  EXPECT_FLOAT_EQ(o->percentile, 10.0f);
  EXPECT_FLOAT_EQ(o->temporal_alpha, 0.25f);
  EXPECT_EQ(o->min_valid_pixels, 50);
  EXPECT_EQ(o->min_obstacle_pixels, 5);
  EXPECT_EQ(o->min_floor_pixels, 7);
  EXPECT_EQ(o->floor_label, 2);
  EXPECT_EQ(o->ceiling_label, 3);
}

TEST(FreeSpaceConfig, EmptyFileKeepsTheDefaults) {
  auto o = nav::parse_free_space_config("# nothing\n\n", "e.conf");
  ASSERT_TRUE(o.is_ok());
  EXPECT_EQ(o->sectors, 72);
}

void expect_error(const std::string& text, const std::string& needle) {
  auto o = nav::parse_free_space_config(text, "bad.conf");
  ASSERT_FALSE(o.is_ok()) << text;
  EXPECT_EQ(o.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(o.status().message().find(needle), std::string::npos) << o.status().message();
}

TEST(FreeSpaceConfig, RefusesBadInputNamingTheKey) {
  expect_error("sector = 72\n", "bad.conf:1: unknown key 'sector'");
  expect_error("\nmount_height = tall\n", "bad.conf:2: 'mount_height' needs a number");
  expect_error("mount_height = 0.5m\n", "'mount_height'");
  expect_error("max_range = nan\n", "'max_range'");
  expect_error("sectors = 1000\n", "'sectors' needs an integer 1..360");
  expect_error("sectors = 7.5\n", "'sectors'");
  expect_error("sectors = 8\nsectors = 9\n", "bad.conf:2: key 'sectors' given twice");
  expect_error("percentile 5\n", "expected 'key = value'");
  expect_error("percentile = 70\n", "bad.conf:1: 'percentile' needs a number 0..50");
  expect_error("floor_label = 256\n", "'floor_label'");
  expect_error("temporal_alpha = 0\n", "'temporal_alpha' needs a number above 0..1");
  expect_error("max_range =\n", "'max_range'");
}

TEST(FreeSpaceConfig, ReadsTheBoundaryScaleMaskAndMountKeys) {
  const char* text =
      "boundary_gap = 3\n"
      "boundary_bridge = 20\n"
      "boundary_percentile = 20\n"
      "disagreement_ratio = 2\n"
      "depth_scale_min = 0.5\n"
      "depth_scale_max = 2\n"
      "depth_scale_alpha = 0.1\n"
      "depth_scale_min_pixels = 50\n"
      "scale_horizon_margin_deg = 10\n"
      "self_mask_depression_deg = 60\n"
      "mount_check_angle_deg = 5\n"
      "mount_check_height = 0.15\n"
      "mount_check_frames = 30\n"
      "unknown_ratio = 3\n";
  auto o = nav::parse_free_space_config(text, "n.conf");
  ASSERT_TRUE(o.is_ok()) << o.status().to_string();
  const double rad = std::numbers::pi / 180;
  EXPECT_EQ(o->boundary_gap_px, 3);
  EXPECT_EQ(o->boundary_bridge_px, 20);
  EXPECT_FLOAT_EQ(o->boundary_percentile, 20.0f);
  EXPECT_FLOAT_EQ(o->disagreement_ratio, 2.0f);
  EXPECT_FLOAT_EQ(o->depth_scale_min, 0.5f);
  EXPECT_FLOAT_EQ(o->depth_scale_max, 2.0f);
  EXPECT_FLOAT_EQ(o->depth_scale_alpha, 0.1f);
  EXPECT_EQ(o->depth_scale_min_pixels, 50);
  EXPECT_NEAR(o->scale_horizon_margin_rad, 10 * rad, 1e-6);
  EXPECT_NEAR(o->self_mask_depression_rad, 60 * rad, 1e-6);
  EXPECT_NEAR(o->mount_check_angle_rad, 5 * rad, 1e-6);
  EXPECT_FLOAT_EQ(o->mount_check_height_m, 0.15f);
  EXPECT_EQ(o->mount_check_frames, 30);
  EXPECT_FLOAT_EQ(o->unknown_ratio, 3.0f);
  EXPECT_FLOAT_EQ(nav::FreeSpaceOptions{}.unknown_ratio, 4.0f);
  // Below the disagreement ratio there would be disagreements that are neither.
  expect_error("unknown_ratio = 1.2\n", "unknown_ratio must be in disagreement_ratio..100");
  EXPECT_TRUE(nav::parse_free_space_config("unknown_ratio = 1.5\n", "u.conf").is_ok());

  expect_error("boundary_bridge = 1\n", "boundary_bridge in boundary_gap..256");
  expect_error("disagreement_ratio = 1\n", "'disagreement_ratio' needs a number above 1..10");
  expect_error("depth_scale_min = 1.5\n", "'depth_scale_min' needs a number above 0..1");
  expect_error("depth_scale_alpha = 0\n", "depth_scale_alpha");
  expect_error("self_mask_depression_deg = 95\n", "self_mask_depression");
  expect_error("mount_check_frames = 0\n", "'mount_check_frames'");
  expect_error("mount_check_height = -1\n", "'mount_check_height' needs a number 0..10");
}

TEST(FreeSpaceConfig, MissingFileIsNotFound) {
  auto o = nav::read_free_space_config("/nonexistent/panonav.conf");
  ASSERT_FALSE(o.is_ok());
  EXPECT_EQ(o.status().code(), StatusCode::kNotFound);
  EXPECT_NE(o.status().message().find("/nonexistent/panonav.conf"), std::string::npos);
}

}  // namespace
}  // namespace panonav
