// SPDX-License-Identifier: Apache-2.0
// `panonav sectors` as a user runs it: a ray-cast room written as depth.npy and labels.png gives
// the room's wall distances in the promised JSON, a config file changes the sector count, and
// bad input gets a message naming the file or key and a non-zero exit.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "codecs/image_file.hpp"
#include "codecs/npy_file.hpp"
#include "common/run_command.hpp"
#include "model/json.hpp"
#include "nav/room_scene.hpp"

namespace panonav {
namespace {

const std::string kBin = PANONAV_CLI_PATH;

using Outcome = testing::CommandOutcome;

Outcome run(const std::string& args) {
  return testing::run_command(kBin + " " + args);
}

class SectorsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest runs them in parallel.
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = (std::filesystem::temp_directory_path() / ("panonav_sectors_cli_test_" + test)).string();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    testing::Room room;
    room.front = 3.0;
    room.back = 2.0;
    room.left = 1.5;
    room.right = 2.5;
    const testing::Maps m = testing::render(room, testing::Pose{}, 256, 128);
    const std::size_t shape[2] = {128, 256};
    ASSERT_TRUE(codecs::write_npy_f32(depth(), shape, m.depth).is_ok());
    ASSERT_TRUE(codecs::write_png_gray(labels(), m.label_view()).is_ok());
  }
  std::string depth() const { return dir_ + "/depth.npy"; }
  std::string labels() const { return dir_ + "/labels.png"; }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  std::string dir_;
};

std::size_t count_of(const std::string& s, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = s.find(needle); p != std::string::npos; p = s.find(needle, p + 1)) ++n;
  return n;
}

TEST_F(SectorsCli, JsonHasEverySectorWithTheRoomsRanges) {
  const std::string conf = write("p0.conf", "percentile = 0\n");
  const Outcome r = run("sectors " + depth() + " " + labels() + " --json --config " + conf);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.rfind("{\"sectors\": [", 0), 0u) << r.out;
  EXPECT_EQ(count_of(r.out, "\"angle_deg\""), 72u);
  EXPECT_EQ(count_of(r.out, "\"state\": \"obstacle\""), 72u);
  // Sector 0 faces the front wall at 3 m, sector 18 (90 degrees) the left wall at 1.5 m.
  EXPECT_NE(r.out.find("{\"angle_deg\": 0.0000, \"range_m\": 3.00"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("{\"angle_deg\": 90.0000, \"range_m\": 1.50"), std::string::npos) << r.out;
}

TEST_F(SectorsCli, ConfigSetsTheSectorCountAndTableIsTheDefault) {
  const std::string conf = write("eight.conf", "# coarse\nsectors = 8\n");
  const Outcome r = run("sectors " + depth() + " " + labels() + " --config " + conf);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(count_of(r.out, "obstacle"), 8u) << r.out;
  EXPECT_NE(r.out.find("angle_deg"), std::string::npos);
}

TEST_F(SectorsCli, PlotIsWrittenAsA512SquarePng) {
  const std::string plot = dir_ + "/plot.png";
  const Outcome r = run("sectors " + depth() + " " + labels() + " --plot " + plot);
  ASSERT_EQ(r.code, 0) << r.out;
  auto image = codecs::read_image_file(plot);
  ASSERT_TRUE(image.is_ok()) << image.status().to_string();
  EXPECT_EQ(image->width(), 512);
  EXPECT_EQ(image->height(), 512);
}

TEST_F(SectorsCli, ThePlotNeverOverwritesAnInput) {
  const auto before = std::filesystem::file_size(labels());
  Outcome r = run("sectors " + depth() + " " + labels() + " --plot " + labels());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--plot " + labels() + ": is the input " + labels()), std::string::npos)
      << r.out;
  EXPECT_EQ(std::filesystem::file_size(labels()), before);
  // Another spelling of the same file, and a symlink to one.
  r = run("sectors " + depth() + " " + labels() + " --plot " + dir_ + "/./depth.npy");
  EXPECT_EQ(r.code, 1);
  std::filesystem::create_symlink(labels(), dir_ + "/link.png");
  r = run("sectors " + depth() + " " + labels() + " --plot " + dir_ + "/link.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("is a symlink"), std::string::npos) << r.out;
  EXPECT_EQ(std::filesystem::file_size(labels()), before);
}

TEST_F(SectorsCli, BadInputIsNamed) {
  Outcome r = run("sectors " + dir_ + "/missing.npy " + labels());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("missing.npy"), std::string::npos) << r.out;

  const std::string conf = write("bad.conf", "sectors = 8\nmax_rnage = 4\n");
  r = run("sectors " + depth() + " " + labels() + " --config " + conf);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bad.conf:2: unknown key 'max_rnage'"), std::string::npos) << r.out;

  // A label image of another size than the depth map.
  const testing::Maps small = testing::render(testing::Room{}, testing::Pose{}, 64, 32);
  ASSERT_TRUE(codecs::write_png_gray(dir_ + "/small.png", small.label_view()).is_ok());
  r = run("sectors " + depth() + " " + dir_ + "/small.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("small.png: label image is 64x32"), std::string::npos) << r.out;

  // 255 is no class id (the "unlabelled" value of datasets).
  testing::Maps m = testing::render(testing::Room{}, testing::Pose{}, 256, 128);
  m.labels[1000] = 255;
  ASSERT_TRUE(codecs::write_png_gray(dir_ + "/l255.png", m.label_view()).is_ok());
  r = run("sectors " + depth() + " " + dir_ + "/l255.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("l255.png: pixel 232,3 has label 255"), std::string::npos) << r.out;

  r = run("sectors " + depth());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("usage:"), std::string::npos);
}

}  // namespace
}  // namespace panonav

namespace panonav {
namespace {

// The room of SectorsCli with its depth `factor` times too long, as a learned depth can be.
class SectorsCliScaled : public SectorsCli {
 protected:
  void scale_depth(float factor) {
    testing::Room room;
    room.front = 3.0;
    room.back = 2.0;
    room.left = 1.5;
    room.right = 2.5;
    testing::Maps m = testing::render(room, testing::Pose{}, 256, 128);
    for (float& d : m.depth) d *= factor;
    const std::size_t shape[2] = {128, 256};
    ASSERT_TRUE(codecs::write_npy_f32(depth(), shape, m.depth).is_ok());
  }
};

TEST_F(SectorsCliScaled, JsonCarriesTheDiagnosticsAndTheFittedScale) {
  scale_depth(1.3f);
  const Outcome r = run("sectors " + depth() + " " + labels() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto doc = json::parse(r.out);
  ASSERT_TRUE(doc.is_ok()) << doc.status().to_string() << "\n" << r.out;
  const json::Value* diag = doc->find("diagnostics");
  ASSERT_NE(diag, nullptr);
  const json::Value* scale = diag->find("depth_scale");
  ASSERT_TRUE(scale != nullptr && scale->is_number()) << r.out;
  EXPECT_NEAR(scale->as_double(), 1.0 / 1.3, 0.03);
  const json::Value* raw = diag->find("depth_scale_raw");
  ASSERT_TRUE(raw != nullptr && raw->is_number());
  EXPECT_NEAR(raw->as_double(), 1.0 / 1.3, 0.03);
  const json::Value* pixels = diag->find("scale_pixels");
  ASSERT_TRUE(pixels != nullptr && pixels->is_number());
  EXPECT_GT(pixels->as_double(), 0.0);
  const json::Value* mount = diag->find("mount");
  ASSERT_TRUE(mount != nullptr && mount->is_object());
  for (const char* key : {"roll_deg", "pitch_deg", "height_m", "mount_suspect", "points"}) {
    EXPECT_NE(mount->find(key), nullptr) << key;
  }
  ASSERT_NE(mount->find("mount_suspect"), nullptr);
  EXPECT_TRUE(mount->find("mount_suspect")->is_bool());
  EXPECT_FALSE(mount->find("mount_suspect")->as_bool());  // the mount is level, as configured
  const json::Value* sectors = doc->find("sectors");
  ASSERT_TRUE(sectors != nullptr && sectors->is_array());
  ASSERT_EQ(sectors->items().size(), 72u);
  for (const json::Value& s : sectors->items()) {
    ASSERT_NE(s.find("source"), nullptr);
    EXPECT_TRUE(s.find("source")->is_string());
    EXPECT_NE(s.find("boundary_m"), nullptr);
    EXPECT_NE(s.find("depth_obstacle_m"), nullptr);
    EXPECT_NE(s.find("floor_open"), nullptr);
  }
  // Scaled back, sector 0 still faces the front wall at 3 m.
  const json::Value* range = sectors->items()[0].find("range_m");
  ASSERT_TRUE(range != nullptr && range->is_number());
  EXPECT_NEAR(range->as_double(), 3.0, 0.15);
}

TEST_F(SectorsCliScaled, TableEndsWithTheScaleAndMountSummary) {
  scale_depth(1.3f);
  const Outcome r = run("sectors " + depth() + " " + labels());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto line = r.out.find("depth scale 0.7");
  ASSERT_NE(line, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mount check: roll", line), std::string::npos) << r.out;
}

}  // namespace
}  // namespace panonav
