// SPDX-License-Identifier: Apache-2.0
// Bad frames in a replayed stream, as a user meets them (issue 18's reproductions 1 and 2): a
// truncated PNG and a frame of another size among good ones. `panonav run` must reach the end
// of the stream, name each bad file once in its log, infer every good frame and end can.log
// with the stop scan; `panonav replay` must process the frames after the bad one, end can.log
// with the stop scan, name the file once per message, and exit non-zero saying how many
// frames it skipped (the replay resizes each frame on its own, so only the truncated one is).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "codecs/image_file.hpp"
#include "common/run_command.hpp"
#include "daemon/can_log_reader.hpp"
#include "daemon/test_bus.hpp"
#include "daemon/test_scenes.hpp"

namespace panonav_test {
namespace {

namespace fs = std::filesystem;
const std::string kBin = PANONAV_CLI_PATH;

std::size_t occurrences(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++n;
  }
  return n;
}

// Five good 512x256 frames (0, 1, 3, 5, 6), a truncated PNG (2) and a 256x128 frame (4).
std::string folder_with_bad_frames(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panonav_replay_faults_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const std::string scenes = std::string(PANONAV_SOURCE_DIR) + "/data/scenes/";
  for (int i : {0, 1, 3, 5, 6}) {
    fs::copy_file(scenes + "00000" + std::to_string(i) + "_rgb.png",
                  dir / "frames" / ("frame_" + std::to_string(i) + ".png"));
  }
  std::ifstream whole(scenes + "000002_rgb.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(whole)), {});
  std::ofstream(dir / "frames" / "frame_2.png", std::ios::binary) << bytes.substr(0, 4000);
  auto small = panonav::vision::RgbImage::create(256, 128);
  EXPECT_TRUE(small.is_ok());
  EXPECT_TRUE(
      panonav::codecs::write_png_rgb((dir / "frames" / "frame_4.png").string(), small->view()));
  return dir.string();
}

Decoded decoded_log(const std::string& path) {
  int bad = 0;
  const Decoded d = decode(read_candump_log(path, &bad));
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(d.rejected, 0);
  return d;
}

TEST(ReplayFaults, TheDaemonStepsPastBadFramesToTheEndOfTheStream) {
  const std::string dir = folder_with_bad_frames("run");
  const std::string config = dir + "/panonav.yaml";
  std::ofstream(config) << "camera:\n  backend: replay\n  device: " << dir
                        << "/frames\n  fps: 20\n  timeout_ms: 500\n"
                        << "model:\n  path: " << kTinyModel << "\n  threads: 1\n"
                        << "can:\n  backend: log\n  log_path: " << dir << "/can.log\n"
                        << "logging:\n  stats_period_s: 0\n";
  const auto r = panonav::testing::run_command("timeout 60 " + kBin + " run --config " + config);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("the camera stream ended"), std::string::npos) << r.out;
  // Each bad file is named once, with why.
  EXPECT_EQ(occurrences(r.out, "frame_2.png"), 1u) << r.out;
  EXPECT_EQ(occurrences(r.out, "frame_4.png"), 1u) << r.out;
  EXPECT_NE(r.out.find("frame_4.png: 256x128"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("camera errors 2"), std::string::npos) << r.out;
  // One scan per good frame (none fail-safe: single bad frames are no camera fault), then the
  // stop scan.
  EXPECT_NE(r.out.find("fail-safe scans 0"), std::string::npos) << r.out;
  const Decoded d = decoded_log(dir + "/can.log");
  ASSERT_EQ(d.scans.size(), 6u);
  EXPECT_TRUE(is_stop(d.scans.back()));
}

TEST(ReplayFaults, ReplayGoesOnAfterABadFrameAndEndsWithTheStopScan) {
  const std::string dir = folder_with_bad_frames("replay");
  const auto r =
      panonav::testing::run_command(kBin + " replay --model " + kTinyModel + " --frames " + dir +
                                    "/frames --out " + dir + "/out");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("1 of 7 frames could not be processed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[6] frame_6.png: "), std::string::npos) << "frames after the bad one";
  EXPECT_NE(r.out.find("[2] frame_2.png: skipped: "), std::string::npos) << r.out;
  // The path once per message, not twice.
  EXPECT_EQ(occurrences(r.out, dir + "/frames/frame_2.png"), 1u) << r.out;
  const Decoded d = decoded_log(dir + "/out/can.log");
  ASSERT_EQ(d.scans.size(), 7u);  // six frames and the stop scan
  EXPECT_TRUE(is_stop(d.scans.back()));
}

}  // namespace
}  // namespace panonav_test
