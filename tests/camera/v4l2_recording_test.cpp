// SPDX-License-Identifier: Apache-2.0
// What `panonav record` does, end to end without hardware: frames from the V4L2 backend (on the
// fake device) written with RecordingWriter and played back by RecordingCamera must come out
// with the driver's bytes, sizes, stride, timestamps and sequence numbers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "camera/fake_v4l2_device.hpp"
#include "linux/v4l2_camera.hpp"
#include "replay/recording_camera.hpp"
#include "replay/recording_writer.hpp"

namespace panonav {
namespace {

using panonav_test::FakeV4l2Device;
using std::chrono::milliseconds;

struct Seen {
  std::vector<std::uint8_t> bytes;
  std::int64_t timestamp_ns;
  std::uint64_t sequence;
};

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("panonav_v4l2rec_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void round_trip(FakeV4l2Device& dev, V4l2CameraOptions o, std::uint32_t mjpeg_bytes,
                const std::string& path) {
  o.device = dev.path;
  auto cam = V4l2Camera::create(o, dev);
  ASSERT_TRUE(cam.is_ok());
  ASSERT_TRUE((*cam)->start().is_ok());
  auto writer = replay::RecordingWriter::create(path, (*cam)->format());
  ASSERT_TRUE(writer.is_ok()) << writer.status().to_string();
  std::vector<Seen> seen;
  for (int i = 0; i < 8; ++i) {
    dev.deliver(1 + i % 2, mjpeg_bytes != 0 ? mjpeg_bytes + 37 * i : 0);
    Frame f;
    ASSERT_TRUE((*cam)->next(&f, milliseconds(10)).is_ok());
    seen.push_back({{f.data, f.data + f.bytes_used}, f.timestamp_ns, f.sequence});
    ASSERT_TRUE((*writer)->write(f).is_ok());
    ASSERT_TRUE((*cam)->release(&f).is_ok());
  }
  ASSERT_TRUE((*writer)->close().is_ok());
  const CameraFormat want = (*cam)->format();

  auto replay = replay::RecordingCamera::open(path, {replay::ReplayPacing::kFastest, false});
  ASSERT_TRUE(replay.is_ok()) << replay.status().to_string();
  const CameraFormat got = (*replay)->format();
  EXPECT_EQ(got.format, want.format);
  EXPECT_EQ(got.width, want.width);
  EXPECT_EQ(got.height, want.height);
  EXPECT_EQ(got.row_stride, want.row_stride);
  EXPECT_EQ(got.max_frame_bytes, want.max_frame_bytes);
  ASSERT_TRUE((*replay)->start().is_ok());
  for (const Seen& s : seen) {
    Frame f;
    ASSERT_TRUE((*replay)->next(&f, milliseconds(0)).is_ok());
    ASSERT_EQ(f.bytes_used, s.bytes.size());
    EXPECT_EQ(std::memcmp(f.data, s.bytes.data(), s.bytes.size()), 0);
    EXPECT_EQ(f.timestamp_ns, s.timestamp_ns);
    EXPECT_EQ(f.sequence, s.sequence);
    ASSERT_TRUE((*replay)->release(&f).is_ok());
  }
  // Every other frame had a stale one before it, so the sequence numbers have gaps.
  EXPECT_EQ(seen.back().sequence, 11u);
  std::filesystem::remove(path);
}

TEST(V4l2Recording, PaddedNv12FramesRoundTrip) {
  FakeV4l2Device dev;
  dev.offers = {{V4L2_PIX_FMT_NV12, {{320, 240}}}};
  dev.stride_pad = 16;
  V4l2CameraOptions o;
  o.format = PixelFormat::kNv12;
  o.width = 320;
  o.height = 240;
  round_trip(dev, o, 0, temp_file("nv12.pnrec"));
}

TEST(V4l2Recording, MjpegFramesRoundTrip) {
  FakeV4l2Device dev;
  V4l2CameraOptions o;
  o.format = PixelFormat::kMjpeg;
  o.width = 1920;
  o.height = 1080;
  round_trip(dev, o, 20000, temp_file("mjpeg.pnrec"));
}

}  // namespace
}  // namespace panonav
