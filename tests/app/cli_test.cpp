// SPDX-License-Identifier: Apache-2.0
// The panonav program as a user runs it: `infer` writes every promised file with the promised
// shapes and consistent contents, `bench --json` prints the promised keys, and bad input gets
// a clear message and a non-zero exit.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/npy.hpp"
#include "common/run_command.hpp"
#include "replay/image_file.hpp"
#include "vision/colormap.hpp"

namespace panonav {
namespace {

const std::string kBin = PANONAV_CLI_PATH;
const std::string kModel = std::string(PANONAV_FIXTURE_DIR) + "/parity/tiny18/model.safetensors";
const std::string kImage = std::string(PANONAV_SOURCE_DIR) + "/data/room1.png";

using Outcome = testing::CommandOutcome;

Outcome run(const std::string& args) {
  return testing::run_command(kBin + " " + args);
}

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("panonav_cli_test_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

TEST(Cli, InferWritesConsistentOutputs) {
  const std::string dir = temp_dir("infer");
  const Outcome r = run("infer " + kModel + " " + kImage + " --out " + dir + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("512x256 -> 128x64"), std::string::npos) << r.out;

  auto depth = testing::read_npy<float>(dir + "/depth.npy");
  auto logits = testing::read_npy<float>(dir + "/logits.npy");
  ASSERT_TRUE(depth.is_ok() && logits.is_ok());
  EXPECT_EQ(depth->shape, (std::vector<std::size_t>{64, 128}));
  EXPECT_EQ(logits->shape, (std::vector<std::size_t>{14, 64, 128}));
  for (float d : depth->data) ASSERT_GE(d, 0.0f);

  auto labels = replay::read_image_file(dir + "/labels.png");
  auto semantic = replay::read_image_file(dir + "/semantic.png");
  auto depth_png = replay::read_image_file(dir + "/depth.png");
  ASSERT_TRUE(labels.is_ok() && semantic.is_ok() && depth_png.is_ok());
  ASSERT_EQ(labels->width(), 128);
  ASSERT_EQ(labels->height(), 64);
  EXPECT_EQ(depth_png->width(), 128);
  // labels.png is the first maximum over the C x H x W logits, and semantic.png its colours.
  const auto palette = vision::fredsnet_palette();
  for (std::size_t p = 0; p < 64 * 128; ++p) {
    std::size_t best = 0;
    for (std::size_t c = 1; c < 14; ++c) {
      if (logits->data[c * 64 * 128 + p] > logits->data[best * 64 * 128 + p]) best = c;
    }
    const std::uint8_t* px = labels->data() + 3 * p;  // grey decoded to RGB
    ASSERT_EQ(px[0], best) << "pixel " << p;
    const std::uint8_t* rgb = semantic->data() + 3 * p;
    ASSERT_EQ(rgb[0], palette[best].r);
    ASSERT_EQ(rgb[1], palette[best].g);
    ASSERT_EQ(rgb[2], palette[best].b);
  }
}

TEST(Cli, BenchJsonHasThePromisedKeys) {
  const Outcome r = run("bench " + kModel + " --frames 2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"ms_per_frame\"", "\"gmac_per_frame\"", "\"arena_bytes\"",
                          "\"arena_lower_bound_bytes\"", "\"precision\": \"fp32\""}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing from " << r.out;
  }
}

TEST(Cli, BadInputsNameWhatIsWrong) {
  Outcome r = run("infer /nonexistent/model.safetensors " + kImage + " --out /tmp/x");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("/nonexistent/model.safetensors"), std::string::npos) << r.out;

  r = run("infer " + kModel + " /nonexistent/frame.png --out /tmp/x");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("/nonexistent/frame.png"), std::string::npos) << r.out;

  r = run("infer " + kModel + " " + kImage + " --out /tmp/x --threads zero");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--threads"), std::string::npos) << r.out;

  r = run("bench " + kModel + " --bogus");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--bogus"), std::string::npos) << r.out;

  r = run("infer " + kModel);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("usage"), std::string::npos) << r.out;

  r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("frobnicate"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace panonav
