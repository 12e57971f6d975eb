// SPDX-License-Identifier: Apache-2.0
// The commands' files as a user meets them: `calibrate` reads any folder of panoramas of any
// size, and `infer` never writes through a symlink or onto its input, writing nothing then.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <utility>

#include "app/cli_harness.hpp"
#include "common/run_command.hpp"
#include "model/json.hpp"

namespace panonav {
namespace {

using cli_test::kBin;
using cli_test::kImage;
using cli_test::kModel;
using cli_test::Outcome;
using cli_test::run;

std::string temp_dir(const std::string& name) {
  return cli_test::temp_dir("panonav_cli_files_test_", name);
}

}  // namespace
}  // namespace panonav

namespace panonav {
namespace {

// The ranges `calibrate` writes, by tensor name: {min, max}.
std::map<std::string, std::pair<double, double>> calibrated_ranges(const std::string& file,
                                                                   int* frames) {
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  auto doc = json::parse(text);
  std::map<std::string, std::pair<double, double>> out;
  if (!doc.is_ok()) return out;
  *frames = static_cast<int>(doc->find("frames")->as_double());
  for (const json::Member& m : doc->find("activations")->members()) {
    out[m.key] = {m.value.find("min")->as_double(), m.value.find("max")->as_double()};
  }
  return out;
}

TEST(Cli, CalibrateTakesAnyFolderOfPanoramasOfAnySize) {
  // Two frames of different sizes and formats, neither at the model's 128x64.
  const std::string both = temp_dir("calib_both"), a = temp_dir("calib_a"), b = temp_dir("calib_b");
  const std::string jpeg = std::string(PANONAV_FIXTURE_DIR) + "/vision/jpeg/color444_odd.jpg";
  for (const std::string& d : {both, a, b}) std::filesystem::create_directories(d);
  std::filesystem::copy_file(kImage, both + "/1.png");
  std::filesystem::copy_file(jpeg, both + "/2.jpg");
  std::filesystem::copy_file(kImage, a + "/1.png");
  std::filesystem::copy_file(jpeg, b + "/2.jpg");
  std::map<std::string, std::pair<double, double>> ranges[3];
  int frames[3] = {0, 0, 0};
  const std::string dirs[3] = {both, a, b};
  for (int k = 0; k < 3; ++k) {
    const std::string out = dirs[k] + ".json";
    const Outcome r = run("calibrate " + kModel + " " + dirs[k] + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    ranges[k] = calibrated_ranges(out, &frames[k]);
    ASSERT_FALSE(ranges[k].empty()) << out;
  }
  EXPECT_EQ(frames[0], 2);
  EXPECT_EQ(frames[1], 1);
  // Over both frames, each tensor's extremes are those of the two frames calibrated alone.
  std::size_t differ = 0;
  for (const auto& [name, r] : ranges[0]) {
    const auto& ra = ranges[1].at(name);
    const auto& rb = ranges[2].at(name);
    EXPECT_EQ(r.first, std::min(ra.first, rb.first)) << name;
    EXPECT_EQ(r.second, std::max(ra.second, rb.second)) << name;
    if (ra != rb) ++differ;
  }
  EXPECT_GT(differ, ranges[0].size() / 2);  // the two frames really are different inputs
}

}  // namespace
}  // namespace panonav

namespace panonav {
namespace {

TEST(Cli, InferNeverWritesThroughASymlinkAndWritesNothingThen) {
  const std::string dir = temp_dir("infer_symlink");
  std::filesystem::create_directories(dir);
  { std::ofstream(dir + "/target") << "precious"; }
  std::filesystem::create_symlink(dir + "/target", dir + "/semantic.png");
  const Outcome r = run("infer " + kModel + " " + kImage + " --out " + dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find(dir + "/semantic.png: is a symlink"), std::string::npos) << r.out;
  std::ifstream in(dir + "/target");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), "precious");
  // Checked before anything was written: no depth.npy either.
  EXPECT_FALSE(std::filesystem::exists(dir + "/depth.npy"));
  // Nor may an output be the input image.
  const std::string copy = dir + "/labels.png";
  std::filesystem::remove(dir + "/semantic.png");
  std::filesystem::copy_file(kImage, copy);
  const Outcome onto = run("infer " + kModel + " " + copy + " --out " + dir);
  EXPECT_EQ(onto.code, 1);
  EXPECT_NE(onto.out.find("is the input"), std::string::npos) << onto.out;
}

}  // namespace
}  // namespace panonav
