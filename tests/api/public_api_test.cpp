// SPDX-License-Identifier: Apache-2.0
// The installed API (docs/API.md) used as an integrator uses it: the backends' factories, the
// scan sender over a CAN log read back, and FreeSpace on the sample scenes' exact depth and
// labels against the scenes' exact sectors (computed by tools/scenegen from the geometry).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "eval/scene_folder.hpp"  // fixtures: the scenes' files and exact maps
#include "eval/scene_images.hpp"
#include "eval/scene_meta.hpp"
#include "panonav/cameras.hpp"
#include "panonav/can_buses.hpp"
#include "panonav/can_scan_sender.hpp"
#include "panonav/free_space.hpp"
#include "panonav/image_io.hpp"
#include "scan_assembler.h"

namespace panonav {
namespace {

using std::chrono::milliseconds;
const std::string kScenes = std::string(PANONAV_SOURCE_DIR) + "/data/scenes";

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("panonav_api_test_" + name)).string();
}

#if defined(PANONAV_TEST_IMAGE_IO)
TEST(PublicApi, ReplayCameraDeliversEverySampleFrameThenEndOfStream) {
  CameraOptions o;
  o.backend = CameraBackend::kReplay;
  o.device = kScenes;
  o.realtime_pacing = false;
  auto camera = open_camera(o);
  ASSERT_TRUE(camera.is_ok()) << camera.status().to_string();
  ASSERT_TRUE((*camera)->start().is_ok());
  EXPECT_FALSE(camera_clock_is_monotonic(o.backend));
  int frames = 0;
  Status s;
  for (;;) {
    Frame f;
    s = (*camera)->next(&f, milliseconds(1000));
    if (!s) break;
    EXPECT_EQ(f.format, PixelFormat::kRgb24);
    EXPECT_EQ(f.width, 512);
    EXPECT_EQ(f.height, 256);
    ++frames;
    ASSERT_TRUE((*camera)->release(&f).is_ok());
  }
  EXPECT_EQ(frames, 8);
  EXPECT_EQ(s.code(), StatusCode::kEndOfStream) << s.to_string();
  EXPECT_TRUE(is_camera_end_of_stream(s));
  auto image = read_image_file("/nonexistent/frame.png");
  EXPECT_EQ(image.status().code(), StatusCode::kNotFound);
}
#else
TEST(PublicApi, WithoutImageIoImagesAreUnsupported) {
  EXPECT_FALSE(image_io_available());
  EXPECT_EQ(read_image_file(kScenes + "/000000_rgb.png").status().code(), StatusCode::kUnsupported);
}
#endif

TEST(PublicApi, MissingSourcesAreNamed) {
  CameraOptions o;
  o.backend = CameraBackend::kRecording;
  o.device = "/nonexistent/panonav.rec";
  auto r = open_camera(o);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound) << r.status().to_string();
  EXPECT_NE(r.status().message().find(o.device), std::string::npos) << r.status().message();
  o.backend = CameraBackend::kV4l2;
  o.device = "/dev/panonav-no-such-video";
  auto v = open_camera(o);
  const Status vs = v.is_ok() ? (*v)->start() : v.status();
  EXPECT_EQ(vs.code(), StatusCode::kNotFound) << vs.to_string();
  EXPECT_NE(vs.message().find(o.device), std::string::npos) << vs.message();
}

TEST(PublicApi, ScansSentToACanLogReadBackFrameForFrame) {
  const std::string path = temp_file("scan.log");
  std::filesystem::remove(path);
  CanBusOptions o;
  o.backend = CanBusBackend::kLog;
  o.log_path = path;
  auto bus = open_can_bus(o);
  ASSERT_TRUE(bus.is_ok()) << bus.status().to_string();
  SectorScan scan;
  scan.count = 72;
  scan.angle_increment_rad = static_cast<float>(2.0 * M_PI / 72);
  for (int i = 0; i < 72; ++i) {
    scan.sectors[static_cast<std::size_t>(i)] = {
        0.5f + 0.1f * static_cast<float>(i),
        i % 3 == 0 ? SectorState::kObstacle : SectorState::kFree};
  }
  CanScanSender sender(**bus, CanScanSenderOptions{});
  ASSERT_TRUE(sender.send(scan).is_ok());
  ASSERT_TRUE(sender.send_stop().is_ok());
  ASSERT_TRUE((*bus)->flush().is_ok());
  const std::uint64_t sent = (*bus)->counters().frames_sent;
  bus->reset();

  auto reader = open_can_log_reader(path);
  ASSERT_TRUE(reader.is_ok()) << reader.status().to_string();
  std::vector<CanFrame> frames;
  Result<CanFrame> f = (*reader)->receive(milliseconds(0));
  for (; f.is_ok(); f = (*reader)->receive(milliseconds(0))) frames.push_back(*f);
  EXPECT_EQ(f.status().code(), StatusCode::kEndOfStream) << f.status().to_string();
  ASSERT_EQ(frames.size(), sent);
  // The first scan decodes to the ranges sent, rounded to centimetres.
  panonav_can_scan expect{};
  ASSERT_TRUE(to_can_scan(scan, false, expect).is_ok());
  panonav_can_rx rx;
  panonav_can_rx_init(&rx, PANONAV_CAN_DEFAULT_BASE_ID, 1000);
  int complete = 0;
  for (const CanFrame& c : frames) {
    const panonav_can_frame raw = from_can_frame(c);
    if (panonav_can_rx_feed(&rx, &raw, 0, nullptr) == PANONAV_CAN_RX_SCAN && complete++ == 0) {
      ASSERT_EQ(rx.scan.header.count, 72);
      for (int i = 0; i < 72; ++i) {
        EXPECT_EQ(rx.scan.sectors[i].range_cm, expect.sectors[i].range_cm) << "sector " << i;
        EXPECT_EQ(rx.scan.sectors[i].state, expect.sectors[i].state) << "sector " << i;
      }
    }
  }
  EXPECT_EQ(complete, 2);  // the scan and the STOP scan
  std::filesystem::remove(path);
}

#if defined(PANONAV_TEST_IMAGE_IO)
// The estimator alone, on exact maps, is within centimetres of the geometry's sectors
// (docs/SECTORS.md: median 0.004 m over 60 held-out scenes).
TEST(PublicApi, FreeSpaceOnExactMapsMatchesTheScenesSectors) {
  auto scenes = eval::list_scenes(kScenes);
  ASSERT_TRUE(scenes.is_ok()) << scenes.status().to_string();
  std::vector<double> errors;
  for (const eval::SceneFiles& files : *scenes) {
    auto meta = eval::read_scene_meta(files.json);
    ASSERT_TRUE(meta.is_ok()) << meta.status().to_string();
    eval::SceneImages maps = eval::SceneImages::create(meta->width, meta->height);
    ASSERT_TRUE(eval::read_scene_images(files, maps).is_ok());
    FreeSpaceOptions o;
    o.sectors = meta->truth.count;
    o.mount_height_m = static_cast<float>(meta->camera_height_m);
    o.pitch_rad = static_cast<float>(meta->pitch_rad);
    o.roll_rad = static_cast<float>(meta->roll_rad);
    o.min_obstacle_height_m = static_cast<float>(meta->min_obstacle_height_m);
    o.robot_height_m = static_cast<float>(meta->robot_height_m);
    o.max_range_m = static_cast<float>(meta->max_range_m);
    auto fs = FreeSpace::create(o, maps.width, maps.height);
    ASSERT_TRUE(fs.is_ok()) << fs.status().to_string();
    const auto stride = static_cast<std::size_t>(maps.width);
    SectorScan scan;
    ASSERT_TRUE(fs->compute(DepthView{maps.depth.data(), maps.width, maps.height, stride},
                            LabelView{maps.labels.data(), maps.width, maps.height, stride}, scan)
                    .is_ok());
    ASSERT_EQ(scan.count, meta->truth.count);
    EXPECT_NEAR(fs->diagnostics().depth_scale, 1.0f, 0.02f) << files.json;
    for (int i = 0; i < scan.count; ++i) {
      const Sector& s = scan.sectors[static_cast<std::size_t>(i)];
      const Sector& t = meta->truth.sectors[static_cast<std::size_t>(i)];
      errors.push_back(s.state == SectorState::kUnknown ? t.range_m
                                                        : std::fabs(s.range_m - t.range_m));
    }
  }
  ASSERT_EQ(errors.size(), 8u * 72u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.03) << "median sector error";
}
#endif

}  // namespace
}  // namespace panonav
