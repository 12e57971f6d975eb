// SPDX-License-Identifier: Apache-2.0
// `self_mask_image` as a user sets it (docs/SECTORS.md, "The robot's own body"): a bumper in
// front of the camera is an obstacle a few centimetres away until the key names a mask image of
// it; the mask image, made at twice the maps' size from the exact ray cast of the bumper, is
// resampled to the maps; a colour image, another aspect ratio and a missing file are named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "codecs/image_file.hpp"
#include "codecs/npy_file.hpp"
#include "common/run_command.hpp"
#include "model/json.hpp"
#include "nav/room_scene.hpp"
#include "vision/image.hpp"

namespace panonav {
namespace {

const std::string kBin = PANONAV_CLI_PATH;

testing::Room bumper_room() {
  testing::Room room;
  room.front = 3.0;
  room.back = 2.0;
  room.left = 1.5;
  room.right = 2.5;
  testing::Box bumper{{0.05, -0.2, 0.0}, {0.35, 0.2, 0.3}, testing::kChair, true};
  room.boxes.push_back(bumper);
  return room;
}

class SectorsMaskCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = (std::filesystem::temp_directory_path() / ("panonav_sectors_mask_" + test)).string();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const testing::Maps m = testing::render(bumper_room(), testing::Pose{}, 256, 128);
    const std::size_t shape[2] = {128, 256};
    ASSERT_TRUE(codecs::write_npy_f32(path("depth.npy"), shape, m.depth).is_ok());
    ASSERT_TRUE(codecs::write_png_gray(path("labels.png"), m.label_view()).is_ok());
    // The exact body of the same scene ray-cast at 512 x 256.
    const testing::Maps fine = testing::render(bumper_room(), testing::Pose{}, 512, 256);
    ASSERT_TRUE(codecs::write_png_gray(path("body.png"), fine.body_view()).is_ok());
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string config(const std::string& mask) const {
    const std::string p = path("mask.conf");
    std::ofstream(p) << "self_mask_image = " << mask << "\n";
    return p;
  }
  // Sector 0's state and range from `panonav sectors ... --json`.
  void sector0(const std::string& extra, std::string* state, double* range) const {
    const auto r = testing::run_command(kBin + " sectors " + path("depth.npy") + " " +
                                        path("labels.png") + " --json" + extra);
    ASSERT_EQ(r.code, 0) << r.out;
    auto doc = json::parse(r.out);
    ASSERT_TRUE(doc.is_ok()) << r.out;
    const json::Value& s0 = doc->find("sectors")->items()[0];
    *state = s0.find("state")->text();
    const json::Value* rm = s0.find("range_m");
    *range = rm->is_number() ? rm->as_double() : -1.0;
  }
  std::string dir_;
};

TEST_F(SectorsMaskCli, TheMaskImageRemovesTheRobotsOwnBumper) {
  std::string state;
  double range = 0;
  sector0("", &state, &range);
  EXPECT_EQ(state, "obstacle");
  EXPECT_LT(range, 0.4);  // the bumper itself
  sector0(" --config " + config(path("body.png")), &state, &range);
  EXPECT_EQ(state, "obstacle");
  EXPECT_NEAR(range, 3.0, 0.1);  // the front wall, seen past the bumper
}

TEST_F(SectorsMaskCli, BadMaskImagesAreNamed) {
  // A colour image: most likely a frame with the body painted, not a mask.
  auto rgb = vision::RgbImage::create(512, 256);
  ASSERT_TRUE(rgb.is_ok());
  vision::MutableImageView v = rgb->mutable_view();
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 512; ++x) {
      v.row(y)[3 * x] = 255;
      v.row(y)[3 * x + 1] = 0;
      v.row(y)[3 * x + 2] = 255;
    }
  }
  ASSERT_TRUE(codecs::write_png_rgb(path("painted.png"), rgb->view()).is_ok());
  const std::string head =
      kBin + " sectors " + path("depth.npy") + " " + path("labels.png") + " --config ";
  auto r = testing::run_command(head + config(path("painted.png")));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("painted.png: self mask is not grey"), std::string::npos) << r.out;

  // Another aspect ratio: a mask for another camera or crop.
  std::vector<std::uint8_t> square(256 * 256, 0);
  ASSERT_TRUE(codecs::write_png_gray(path("square.png"), {square.data(), 256, 256, 256}).is_ok());
  r = testing::run_command(head + config(path("square.png")));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("self mask is 256x256, not the aspect ratio of the 256x128 maps"),
            std::string::npos)
      << r.out;

  r = testing::run_command(head + config(path("missing.png")));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("self_mask_image: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missing.png"), std::string::npos) << r.out;
}

// The daemon's configuration: `run --check` checks the file without a model; `replay` loads
// it once at the model's size (the 512 x 256 mask for the 256 x 128 demo model), and a missing
// one stops the run before any frame instead of skipping every frame.
TEST_F(SectorsMaskCli, TheDaemonLoadsTheMaskOnceAndChecksIt) {
  const std::string good = path("good.yaml"), bad = path("bad.yaml");
  std::ofstream(good) << "sectors:\n  self_mask_image: " << path("body.png") << "\n";
  std::ofstream(bad) << "sectors:\n  self_mask_image: " << path("missing.png") << "\n";
  auto r = testing::run_command(kBin + " run --config " + good + " --check");
  EXPECT_EQ(r.code, 0) << r.out;
  r = testing::run_command(kBin + " run --config " + bad + " --check");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("self_mask_image: " + path("missing.png")), std::string::npos) << r.out;

  const std::string cd = "cd " + std::string(PANONAV_SOURCE_DIR) + " && ";
  r = testing::run_command(cd + kBin + " replay --config " + good + " --out " + path("out") +
                           " --threads 1");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("8 frames: latency"), std::string::npos) << r.out;
  r = testing::run_command(cd + kBin + " replay --config " + bad + " --out " + path("out2") +
                           " --threads 1");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(r.out.find("skipped"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("self_mask_image: " + path("missing.png")), std::string::npos) << r.out;
}

}  // namespace
}  // namespace panonav
