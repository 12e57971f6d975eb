// SPDX-License-Identifier: Apache-2.0
// The mock camera that consumer tests script: it plays its script call by call, keeps the
// Camera contract, counts like a real backend and allocates nothing per frame.
#include "camera/mock_camera.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "common/alloc_counter.hpp"

namespace panonav_test {
namespace {

using std::chrono::milliseconds;

TEST(MockCamera, PlaysItsScriptCallByCall) {
  MockCamera cam(MockCamera::rgb24(4, 2));
  cam.frame(100).timeout().frame(200, 7, 2).unplug(2).frame(300).end();
  panonav::Frame f;
  EXPECT_EQ(cam.next(&f, milliseconds(1)).code(), panonav::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(cam.start().is_ok());

  ASSERT_TRUE(cam.next(&f, milliseconds(1)).is_ok());
  EXPECT_EQ(f.timestamp_ns, 100);
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(f.bytes_used, 24u);
  EXPECT_EQ(f.row_stride, 12u);
  EXPECT_EQ(f.data[23], 0);
  ASSERT_TRUE(cam.release(&f).is_ok());

  EXPECT_TRUE(panonav::is_camera_timeout(cam.next(&f, milliseconds(1))));

  ASSERT_TRUE(cam.next(&f, milliseconds(1)).is_ok());
  EXPECT_EQ(f.timestamp_ns, 200);
  EXPECT_EQ(f.sequence, 3u);  // two frames were dropped before it
  EXPECT_EQ(f.data[0], 7);
  ASSERT_TRUE(cam.release(&f).is_ok());

  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(cam.next(&f, milliseconds(1)).code(), panonav::StatusCode::kIoError);
  }
  EXPECT_EQ(cam.stats().reopens, 0u);
  ASSERT_TRUE(cam.next(&f, milliseconds(1)).is_ok());
  EXPECT_EQ(f.timestamp_ns, 300);
  EXPECT_EQ(cam.stats().reopens, 1u);
  ASSERT_TRUE(cam.release(&f).is_ok());
  EXPECT_TRUE(panonav::is_camera_end_of_stream(cam.next(&f, milliseconds(1))));

  const panonav::CameraStats s = cam.stats();
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.dropped, 2u);
  EXPECT_EQ(s.timeouts, 1u);
  EXPECT_EQ(s.errors, 2u);
  EXPECT_EQ(cam.releases, 3);
}

TEST(MockCamera, KeepsTheCameraContract) {
  MockCamera cam(MockCamera::rgb24(4, 2), 2);
  cam.frames(3, 0, 10);
  ASSERT_TRUE(cam.start().is_ok());
  EXPECT_EQ(cam.start().code(), panonav::StatusCode::kFailedPrecondition);
  panonav::Frame a, b, c;
  ASSERT_TRUE(cam.next(&a, milliseconds(1)).is_ok());
  ASSERT_TRUE(cam.next(&b, milliseconds(1)).is_ok());
  EXPECT_NE(a.data, b.data);  // two held frames never share a buffer
  EXPECT_EQ(cam.next(&c, milliseconds(1)).code(), panonav::StatusCode::kFailedPrecondition);
  panonav::Frame copy = a;
  ASSERT_TRUE(cam.release(&a).is_ok());
  EXPECT_EQ(cam.release(&copy).code(), panonav::StatusCode::kFailedPrecondition);
  EXPECT_EQ(cam.held(), 1);
  cam.stop();
  EXPECT_EQ(cam.stops, 1);
  EXPECT_EQ(cam.held(), 0);

  MockCamera absent;
  absent.start_error = panonav::not_found("V4L2 '/dev/video9': no such device");
  EXPECT_EQ(absent.start().message(), "V4L2 '/dev/video9': no such device");
}

TEST(MockCamera, GivenBytesAndEndlessTimeouts) {
  MockCamera cam(MockCamera::rgb24(2, 1));
  cam.frame_with(5, {1, 2, 3, 4, 5, 6});
  cam.timeout_when_done = true;
  ASSERT_TRUE(cam.start().is_ok());
  panonav::Frame f;
  ASSERT_TRUE(cam.next(&f, milliseconds(1)).is_ok());
  EXPECT_EQ(std::vector<std::uint8_t>(f.data, f.data + f.bytes_used),
            (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6}));
  ASSERT_TRUE(cam.release(&f).is_ok());
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(panonav::is_camera_timeout(cam.next(&f, milliseconds(1))));
}

TEST(MockCamera, AllocatesNothingPerFrame) {
  MockCamera cam;
  cam.frames(50, 0, 33000000).timeout(10).unplug(3).frames(50, 0, 33000000);
  ASSERT_TRUE(cam.start().is_ok());
  const std::uint64_t before = panonav::testing::allocation_count();
  int frames = 0;
  for (int i = 0; i < 113; ++i) {
    panonav::Frame f;
    if (cam.next(&f, milliseconds(1)).is_ok()) {
      ++frames;
      if (!cam.release(&f).is_ok()) break;
    }
  }
  EXPECT_EQ(panonav::testing::allocation_count() - before, 0u);
  EXPECT_EQ(frames, 100);
}

}  // namespace
}  // namespace panonav_test
