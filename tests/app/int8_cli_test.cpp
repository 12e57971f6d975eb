// SPDX-License-Identifier: Apache-2.0
// The int8 side of the panonav program: `calibrate` writes the ranges document quantize.py
// reads, and `bench --json`, `infer` and `eval` take an int8 file, which they detect from the
// file (bench reports "precision": "int8").
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "common/run_command.hpp"

namespace panonav {
namespace {

const std::string kBin = PANONAV_CLI_PATH;
// The fp32 file the int8 fixture was made from (tests/nn/int8_engine_test.cpp says how).
const std::string kFp32 = std::string(PANONAV_FIXTURE_DIR) + "/int8/demo-lite-fp32.safetensors";
const std::string kInt8 = std::string(PANONAV_FIXTURE_DIR) + "/int8/demo-lite-int8.safetensors";
const std::string kScenes = std::string(PANONAV_SOURCE_DIR) + "/data/scenes";
const std::string kImage = std::string(PANONAV_SOURCE_DIR) + "/data/room1.png";

testing::CommandOutcome run(const std::string& args) {
  return testing::run_command(kBin + " " + args);
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("panonav_int8_cli_" + name)).string();
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// The demo model declared at 512x256 (the sample scenes' size): same tensors, header edited.
std::string demo_at_512(const std::string& path) {
  std::string file = slurp(kFp32);
  std::uint64_t n = 0;
  std::memcpy(&n, file.data(), 8);
  std::string header = file.substr(8, n);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"\\\"input_h\\\": 128", "\\\"input_h\\\": 256"},
        {"\\\"input_w\\\": 256", "\\\"input_w\\\": 512"}}) {
    const std::size_t at = header.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) header.replace(at, from.size(), to);
  }
  const std::uint64_t m = header.size();
  std::string out(8, '\0');
  std::memcpy(out.data(), &m, 8);
  out += header + file.substr(8 + n);
  std::ofstream(path, std::ios::binary) << out;
  return path;
}

TEST(Int8Cli, CalibrateWritesRangesAndConvs) {
  const std::string model = demo_at_512(temp_path("demo512.safetensors"));
  const std::string out = temp_path("ranges.json");
  const auto r = run("calibrate " + model + " " + kScenes + " --limit 2 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("over 2 frames"), std::string::npos) << r.out;
  const std::string doc = slurp(out);
  for (const char* key :
       {"\"frames\": 2", "\"activations\"", "\"input\": {\"min\"", "\"mean_max\"", "\"p9999_hi\"",
        "\"convs\"", "\"store\": \"feature_extractor.encoder.conv1\"", "\"bn_scale_only\": true",
        "\"group\": \"Encoder.FB1.block.0.conv_ll+gl\"", "\"DepthEstimator.sum\""}) {
    EXPECT_NE(doc.find(key), std::string::npos) << key;
  }
  // A folder without panoramas is refused by name; an int8 file cannot be calibrated again.
  const std::string empty = temp_path("no_frames");
  std::filesystem::create_directories(empty);
  const auto wrong = run("calibrate " + kFp32 + " " + empty + " --out " + out);
  EXPECT_NE(wrong.code, 0);
  EXPECT_NE(wrong.out.find(empty + ": no .png, .jpg or .jpeg frames"), std::string::npos)
      << wrong.out;
  const auto int8 = run("calibrate " + kInt8 + " " + kScenes + " --limit 1 --out " + out);
  EXPECT_NE(int8.code, 0);
  EXPECT_NE(int8.out.find("already int8"), std::string::npos) << int8.out;
}

TEST(Int8Cli, BenchAndInferTakeInt8Files) {
  const auto b = run("bench " + kInt8 + " --frames 2 --json");
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("\"precision\": \"int8\""), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("\"s8conv\""), std::string::npos) << b.out;
  const std::string dir = temp_path("infer");
  std::filesystem::remove_all(dir);
  const auto i = run("infer " + kInt8 + " " + kImage + " --out " + dir);
  ASSERT_EQ(i.code, 0) << i.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/depth.npy"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/labels.png"));
}

}  // namespace
}  // namespace panonav
