// SPDX-License-Identifier: Apache-2.0
// A scene's JSON as panonav-scenegen writes it (docs/SCENEGEN.md), and what is refused.
#include <gtest/gtest.h>

#include <string>

#include "eval/scene_meta.hpp"

namespace panonav::eval {
namespace {

std::string scene_json(const std::string& sectors) {
  return R"({"seed": 1, "width": 128, "height": 64,
  "depth_encoding": {"units_per_metre": 512, "invalid": 65535},
  "camera": {"position": [5.4, 2.0, 1.017126], "height": 1.017126, "yaw": 0.626658,
             "pitch": 0.005377, "roll": -0.027477},
  "room": {"shape": "L", "ceiling_height": 2.4, "outline": [[0, 0]], "boxes": 1},
  "sectors": )" +
         sectors + "}";
}

const std::string kSectors =
    R"({"count": 4, "min_obstacle_height": 0.05, "robot_height": 1.0, "max_range": 10.0,
        "range_m": [1.5, 10.0, 2.25, 0.0], "state": ["obstacle", "free", "obstacle", "unknown"]})";

TEST(SceneMeta, ReadsMountSectorOptionsAndTruth) {
  auto m = parse_scene_meta(scene_json(kSectors), "s.json");
  ASSERT_TRUE(m.is_ok()) << m.status().to_string();
  EXPECT_EQ(m->width, 128);
  EXPECT_EQ(m->height, 64);
  EXPECT_DOUBLE_EQ(m->camera_height_m, 1.017126);
  EXPECT_DOUBLE_EQ(m->pitch_rad, 0.005377);
  EXPECT_DOUBLE_EQ(m->roll_rad, -0.027477);
  EXPECT_DOUBLE_EQ(m->min_obstacle_height_m, 0.05);
  EXPECT_DOUBLE_EQ(m->robot_height_m, 1.0);
  EXPECT_DOUBLE_EQ(m->max_range_m, 10.0);
  ASSERT_EQ(m->truth.count, 4);
  EXPECT_FLOAT_EQ(m->truth.angle_increment_rad, 3.14159265f / 2);
  EXPECT_EQ(m->truth.sectors[0].state, SectorState::kObstacle);
  EXPECT_FLOAT_EQ(m->truth.sectors[0].range_m, 1.5f);
  EXPECT_EQ(m->truth.sectors[1].state, SectorState::kFree);
  EXPECT_FLOAT_EQ(m->truth.sectors[2].range_m, 2.25f);
  EXPECT_EQ(m->truth.sectors[3].state, SectorState::kUnknown);
}

void expect_error(const std::string& text, const std::string& needle) {
  auto m = parse_scene_meta(text, "dir/000004.json");
  ASSERT_FALSE(m.is_ok()) << needle;
  EXPECT_NE(m.status().message().find("dir/000004.json"), std::string::npos)
      << m.status().message();
  EXPECT_NE(m.status().message().find(needle), std::string::npos) << m.status().message();
}

TEST(SceneMeta, ErrorsNameTheFileAndTheKey) {
  expect_error("{\"width\": 128", "not valid JSON");
  expect_error(R"({"width": 128, "height": 64})", "missing key 'camera'");
  expect_error(R"({"width": 128.5, "height": 64})", "'width' should be a whole number");
  std::string no_pitch = scene_json(kSectors);
  no_pitch.replace(no_pitch.find("\"pitch\""), 7, "\"pitcj\"");
  expect_error(no_pitch, "missing key 'camera.pitch'");
  std::string bad_count = kSectors;
  bad_count.replace(bad_count.find("\"count\": 4"), 10, "\"count\": 5");
  expect_error(scene_json(bad_count), "'sectors.range_m' has 4 entries, count says 5");
  std::string bad_state = kSectors;
  bad_state.replace(bad_state.find("\"free\""), 6, "\"open\"");
  expect_error(scene_json(bad_state), "'sectors.state' entry 1");
  std::string negative = kSectors;
  negative.replace(negative.find("1.5"), 3, "-1.5");
  expect_error(scene_json(negative), "'sectors.range_m' entry 0");
  std::string zero_cap = kSectors;
  zero_cap.replace(zero_cap.find("10.0,"), 4, "0.0");
  expect_error(scene_json(zero_cap), "'sectors.max_range' should be > 0");
}

TEST(SceneMeta, MissingFileIsNotFound) {
  auto m = read_scene_meta("/nonexistent/000000.json");
  ASSERT_FALSE(m.is_ok());
  EXPECT_EQ(m.status().code(), StatusCode::kNotFound);
  EXPECT_NE(m.status().message().find("/nonexistent/000000.json"), std::string::npos);
}

}  // namespace
}  // namespace panonav::eval
