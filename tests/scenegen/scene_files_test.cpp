// SPDX-License-Identifier: Apache-2.0
// The files on disk: depth encoding, labels, and byte-for-byte determinism by seed.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "codecs/image_file.hpp"
#include "depth_png.hpp"
#include "ray_caster.hpp"
#include "scene.hpp"
#include "scene_writer.hpp"

namespace panonav::scenegen {
namespace {

namespace fs = std::filesystem;

// One folder per test: ctest runs the tests in parallel.
fs::path temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("scenegen_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(DepthEncoding, UnitsOf1Over512MetreAnd65535Invalid) {
  EXPECT_EQ(encode_depth(1.0f), 512);
  EXPECT_EQ(encode_depth(2.5f), 1280);
  EXPECT_EQ(encode_depth(1.0f / 512), 1);
  EXPECT_EQ(encode_depth(0.0f), 65535);
  EXPECT_EQ(encode_depth(-1.0f), 65535);
  EXPECT_EQ(encode_depth(std::numeric_limits<float>::infinity()), 65535);
  EXPECT_EQ(encode_depth(std::numeric_limits<float>::quiet_NaN()), 65535);
  EXPECT_EQ(encode_depth(65534.0f / 512), 65534);
  EXPECT_EQ(encode_depth(200.0f), 65535);  // beyond 128 m: not representable
}

TEST(DepthPng, ReadsBackAs16BitUnits) {
  const fs::path dir = temp_dir("depth16");
  const std::vector<float> depth = {1.0f,   2.0f, 0.5f, std::numeric_limits<float>::infinity(),
                                    100.0f, 3.25f};
  const std::string path = (dir / "d.png").string();
  ASSERT_TRUE(write_depth_png16(path, depth, 3, 2).is_ok());
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_file(&img, path.c_str()), 0) << img.message;
  EXPECT_EQ(img.width, 3u);
  EXPECT_EQ(img.height, 2u);
  EXPECT_NE(img.format & PNG_FORMAT_FLAG_LINEAR, 0u);  // stored as 16-bit
  img.format = PNG_FORMAT_LINEAR_Y;
  std::vector<png_uint_16> units(6);
  ASSERT_NE(png_image_finish_read(&img, nullptr, units.data(), 0, nullptr), 0) << img.message;
  EXPECT_EQ(units, (std::vector<png_uint_16>{512, 1024, 256, 65535, 51200, 1664}));
  EXPECT_FALSE(write_depth_png16(path, depth, 4, 2).is_ok());
  fs::remove_all(dir);
}

TEST(SceneFiles, EmptyRoomFilesCarryDepthLabelsAndSectors) {
  const fs::path dir = temp_dir("empty_room");
  Camera cam;
  cam.position = {3.0, 2.0, 0.8};
  const Scene s = empty_room(6.0, 4.0, 2.5, cam);
  const Panorama p = render(s, 64, 32);
  ASSERT_TRUE(write_scene_files(dir.string(), 7, s, p, {}).is_ok());
  for (const char* f : {"000007_rgb.png", "000007_depth.png", "000007_labels.png", "000007.json"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  auto labels = codecs::read_image_file((dir / "000007_labels.png").string());
  ASSERT_TRUE(labels.is_ok()) << labels.status().to_string();
  EXPECT_EQ(labels->width(), 64);
  // Grey comes back in all three channels: the bottom row is floor, the top row ceiling.
  EXPECT_EQ(labels->data()[(31 * 64 + 5) * 3], kFloor);
  EXPECT_EQ(labels->data()[(0 * 64 + 5) * 3], kCeiling);
  const std::string json = bytes(dir / "000007.json");
  EXPECT_NE(json.find("\"range_m\": [3.000000, "), std::string::npos) << json;
  EXPECT_NE(json.find("\"position\": [3.000000, 2.000000, 0.800000]"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SceneFiles, SameSeedSameBytesOtherSeedOtherBytes) {
  const fs::path a = temp_dir("seed_a"), b = temp_dir("seed_b"), c = temp_dir("seed_c");
  ASSERT_TRUE(make_scene(a.string(), 0, 1234, 128, 64, {}).is_ok());
  ASSERT_TRUE(make_scene(b.string(), 0, 1234, 128, 64, {}).is_ok());
  ASSERT_TRUE(make_scene(c.string(), 0, 1235, 128, 64, {}).is_ok());
  for (const char* f : {"000000_rgb.png", "000000_depth.png", "000000_labels.png", "000000.json"}) {
    const std::string x = bytes(a / f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_EQ(x, bytes(b / f)) << f;
    EXPECT_NE(x, bytes(c / f)) << f;
  }
  for (const fs::path& d : {a, b, c}) fs::remove_all(d);
}

TEST(SceneFiles, UnwritableFolderIsAnError) {
  const Status st = make_scene("/nonexistent/folder", 0, 1, 16, 8, {});
  EXPECT_FALSE(st.is_ok());
}

}  // namespace
}  // namespace panonav::scenegen
