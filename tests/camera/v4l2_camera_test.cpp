// SPDX-License-Identifier: Apache-2.0
// The V4L2 backend against the scripted fake device: the call sequence of a start, newest-frame
// delivery with stale buffers requeued, timeouts, EINTR/EAGAIN, unplug and reopen with backoff,
// format refusal and size changes, buffer errors, the held-frame limit, zero allocations per
// frame, and that stop() leaves no fd or mapping behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "camera/fake_v4l2_device.hpp"
#include "common/alloc_counter.hpp"
#include "linux/v4l2_camera.hpp"

namespace panonav {
namespace {

using panonav_test::FakeV4l2Device;
using std::chrono::milliseconds;
using Call = FakeV4l2Device::Call;

std::unique_ptr<V4l2Camera> make(FakeV4l2Device& dev, V4l2CameraOptions o = {}) {
  if (o.device.empty()) o.device = dev.path;
  auto c = V4l2Camera::create(std::move(o), dev);
  EXPECT_TRUE(c.is_ok()) << c.status().to_string();
  return c.is_ok() ? std::move(c).value() : nullptr;
}

std::uint64_t sequence_in(const Frame& f) {
  std::uint64_t s = 0;
  std::memcpy(&s, f.data, sizeof(s));
  return s;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(V4l2Camera, StartRunsTheFullIoctlSequence) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  std::vector<std::string> want = {"open", "QUERYCAP", "S_FMT", "REQBUFS"};
  for (int i = 0; i < 4; ++i) {
    want.emplace_back("QUERYBUF");
    want.emplace_back("mmap");
  }
  for (int i = 0; i < 4; ++i) want.emplace_back("QBUF");
  want.emplace_back("STREAMON");
  EXPECT_EQ(dev.log, want);
  EXPECT_EQ(dev.queued_count(), 4);
  EXPECT_EQ(dev.live_mappings(), 4);
  const CameraFormat f = cam->format();
  EXPECT_EQ(f.format, PixelFormat::kYuyv);
  EXPECT_EQ(f.width, 640);
  EXPECT_EQ(f.height, 480);
  EXPECT_EQ(f.row_stride, 1280u);
  EXPECT_EQ(f.max_frame_bytes, 1280u * 480u);
  EXPECT_EQ(dev.protocol_errors, 0);
}

TEST(V4l2Camera, DeliversTheNewestFrameAndRequeuesTheStaleOnes) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  dev.deliver(3);
  Frame f;
  ASSERT_TRUE(cam->next(&f, milliseconds(100)).is_ok());
  EXPECT_EQ(f.sequence, 2u);
  EXPECT_EQ(sequence_in(f), 2u);  // the pixels are those of the newest buffer
  EXPECT_EQ(f.data[100], 2);
  EXPECT_EQ(f.bytes_used, 1280u * 480u);
  EXPECT_EQ(f.format, PixelFormat::kYuyv);
  EXPECT_EQ(f.row_stride, 1280u);
  // The two stale buffers went back to the driver at once; one (ours) is out.
  EXPECT_EQ(dev.queued_count(), 3);
  EXPECT_EQ(cam->stats().dropped, 2u);
  EXPECT_EQ(cam->stats().frames, 1u);
  ASSERT_TRUE(cam->release(&f).is_ok());
  EXPECT_EQ(f.data, nullptr);
  EXPECT_EQ(dev.queued_count(), 4);
  // The ring keeps turning: the next frames use the requeued buffers.
  for (std::uint64_t i = 0; i < 10; ++i) {
    dev.deliver(1);
    ASSERT_TRUE(cam->next(&f, milliseconds(100)).is_ok());
    EXPECT_EQ(sequence_in(f), 3 + i);
    ASSERT_TRUE(cam->release(&f).is_ok());
  }
  EXPECT_EQ(cam->stats().dropped, 2u);
  EXPECT_EQ(dev.protocol_errors, 0);
}

TEST(V4l2Camera, TimestampsComeFromTheBufferWhenMonotonic) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  dev.deliver(1);
  const std::int64_t captured = dev.clock_ns;
  dev.clock_ns += 5000000;  // dequeued 5 ms after the capture
  Frame f;
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  EXPECT_EQ(f.timestamp_ns, captured / 1000 * 1000);  // timeval has microseconds
  ASSERT_TRUE(cam->release(&f).is_ok());

  // Without monotonic stamps the dequeue time stands in.
  dev.timestamp_flags = V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN;
  dev.deliver(1);
  dev.clock_ns += 5000000;
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  EXPECT_EQ(f.timestamp_ns, dev.clock_ns);
  ASSERT_TRUE(cam->release(&f).is_ok());
}

TEST(V4l2Camera, TimeoutHasItsOwnCodeAndIsCounted) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  const std::int64_t before = dev.clock_ns;
  Frame f;
  const Status s = cam->next(&f, milliseconds(50));
  EXPECT_TRUE(is_camera_timeout(s)) << s.to_string();
  EXPECT_TRUE(contains(s.message(), "no frame within 50 ms")) << s.message();
  EXPECT_TRUE(contains(s.message(), "/dev/video0")) << s.message();
  EXPECT_GE(dev.clock_ns - before, 50000000);
  EXPECT_EQ(cam->stats().timeouts, 1u);
  EXPECT_EQ(cam->stats().errors, 0u);
  EXPECT_EQ(f.data, nullptr);
}

TEST(V4l2Camera, EintrAndEagainAreRetried) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  dev.fail(Call::kPoll, EINTR, 2);
  dev.fail(Call::kDqbuf, EINTR);
  dev.fail(Call::kQbuf, EINTR);
  dev.deliver(2);
  Frame f;
  ASSERT_TRUE(cam->next(&f, milliseconds(100)).is_ok());
  EXPECT_EQ(sequence_in(f), 1u);
  ASSERT_TRUE(cam->release(&f).is_ok());
  // A spurious wake-up (poll says ready, DQBUF says EAGAIN) waits on rather than failing.
  dev.deliver(1);
  dev.fail(Call::kDqbuf, EAGAIN);
  dev.auto_deliver = true;
  ASSERT_TRUE(cam->next(&f, milliseconds(100)).is_ok());
  EXPECT_EQ(cam->stats().errors, 0u);
  EXPECT_EQ(dev.protocol_errors, 0);
}

TEST(V4l2Camera, UnplugMidStreamClosesAndReopensWithBackoff) {
  FakeV4l2Device dev;
  dev.path = "/dev/v4l/by-id/usb-Fake_Cam_0001-video-index0";
  V4l2CameraOptions o;
  o.reopen_initial = milliseconds(50);
  o.reopen_max = milliseconds(200);
  auto cam = make(dev, o);
  ASSERT_TRUE(cam->start().is_ok());
  dev.deliver(1);
  Frame f;
  ASSERT_TRUE(cam->next(&f, milliseconds(100)).is_ok());
  ASSERT_TRUE(cam->release(&f).is_ok());

  dev.unplug();
  Status s = cam->next(&f, milliseconds(100));
  EXPECT_EQ(s.code(), StatusCode::kIoError) << s.to_string();
  EXPECT_TRUE(contains(s.message(), "device lost")) << s.message();
  EXPECT_TRUE(contains(s.message(), dev.path)) << s.message();
  EXPECT_FALSE(cam->connected());
  // Everything of the old device was given back.
  EXPECT_EQ(dev.open_fds(), 0);
  EXPECT_EQ(dev.live_mappings(), 0);

  // While it is away, each call waits out its timeout in backoff steps and says so.
  dev.sleeps.clear();
  for (int i = 0; i < 6; ++i) {
    s = cam->next(&f, milliseconds(1000));
    EXPECT_EQ(s.code(), StatusCode::kIoError) << s.to_string();
    EXPECT_FALSE(is_camera_timeout(s));
  }
  // Waits between attempts double from 50 ms up to the 200 ms cap.
  std::vector<std::int64_t> waits;
  for (std::int64_t w : dev.sleeps) waits.push_back(w / 1000000);
  ASSERT_GE(waits.size(), 4u);
  EXPECT_EQ(waits[0], 50);
  EXPECT_EQ(waits[1], 100);
  EXPECT_EQ(waits[2], 200);
  EXPECT_EQ(waits[3], 200);
  EXPECT_EQ(cam->stats().reopens, 0u);
  EXPECT_GT(cam->stats().errors, 4u);

  dev.replug();
  dev.auto_deliver = true;
  s = cam->next(&f, milliseconds(1000));
  ASSERT_TRUE(s.is_ok()) << s.to_string();
  EXPECT_TRUE(cam->connected());
  EXPECT_EQ(cam->stats().reopens, 1u);
  EXPECT_EQ(f.width, 640);
  ASSERT_TRUE(cam->release(&f).is_ok());
  // Every open used the by-id path itself, which follows the camera to its new node.
  for (const std::string& p : dev.opened_paths) EXPECT_EQ(p, dev.path);
  EXPECT_EQ(dev.protocol_errors, 0);
}

TEST(V4l2Camera, EnodevFromPollOrQbufIsAnUnplugToo) {
  for (Call where : {Call::kPoll, Call::kQbuf}) {
    FakeV4l2Device dev;
    auto cam = make(dev);
    ASSERT_TRUE(cam->start().is_ok());
    dev.deliver(1);
    Frame f;
    ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
    dev.fail(where, ENODEV);
    Status s = cam->release(&f);
    if (where == Call::kPoll) {
      ASSERT_TRUE(s.is_ok());
      s = cam->next(&f, milliseconds(10));
    }
    EXPECT_EQ(s.code(), StatusCode::kIoError) << s.to_string();
    EXPECT_TRUE(contains(s.message(), "device lost")) << s.message();
    EXPECT_EQ(dev.open_fds(), 0);
    EXPECT_EQ(dev.live_mappings(), 0);
    // The device is in fact still there: the next call reopens it.
    dev.auto_deliver = true;
    s = cam->next(&f, milliseconds(1000));
    EXPECT_TRUE(s.is_ok()) << s.to_string();
    EXPECT_EQ(cam->stats().reopens, 1u);
  }
}

TEST(V4l2Camera, AHeldFrameKeepsItsMappingUntilReleased) {
  FakeV4l2Device dev;
  V4l2CameraOptions o;
  o.max_held = 2;
  auto cam = make(dev, o);
  ASSERT_TRUE(cam->start().is_ok());
  dev.deliver(1);
  Frame a, b;
  ASSERT_TRUE(cam->next(&a, milliseconds(10)).is_ok());
  dev.unplug();
  EXPECT_EQ(cam->next(&b, milliseconds(10)).code(), StatusCode::kIoError);
  EXPECT_EQ(dev.live_mappings(), 4);  // `a` still points into one
  EXPECT_EQ(sequence_in(a), 0u);
  EXPECT_EQ(cam->next(&b, milliseconds(10)).code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(cam->release(&a).is_ok());
  EXPECT_EQ(dev.live_mappings(), 0);
  EXPECT_EQ(dev.open_fds(), 0);
}

TEST(V4l2Camera, RefusedFormatNamesRequestedAndOffered) {
  FakeV4l2Device dev;
  V4l2CameraOptions o;
  o.format = PixelFormat::kRgb24;
  auto cam = make(dev, o);
  const Status s = cam->start();
  EXPECT_EQ(s.code(), StatusCode::kUnsupported);
  const std::string& m = s.message();
  EXPECT_TRUE(contains(m, "'/dev/video0' (Fake Cam)")) << m;
  EXPECT_TRUE(contains(m, "asked for rgb24 640x480")) << m;
  EXPECT_TRUE(contains(m, "the driver offers YUYV 640x480")) << m;
  EXPECT_TRUE(contains(m, "the device offers YUYV 640x480 1280x720; MJPG 1920x1080")) << m;
  EXPECT_EQ(dev.open_fds(), 0);
  EXPECT_EQ(dev.live_mappings(), 0);
  Frame f;
  EXPECT_EQ(cam->next(&f, milliseconds(1)).code(), StatusCode::kFailedPrecondition);
}

TEST(V4l2Camera, ASizeTheDriverChangedIsRefusedUnlessAccepted) {
  FakeV4l2Device dev;
  V4l2CameraOptions o;
  o.width = 1000;
  o.height = 500;
  auto cam = make(dev, o);
  const Status s = cam->start();
  EXPECT_EQ(s.code(), StatusCode::kUnsupported);
  EXPECT_TRUE(contains(s.message(), "asked for yuyv 1000x500")) << s.message();
  EXPECT_TRUE(contains(s.message(), "the driver offers YUYV 640x480")) << s.message();

  o.accept_driver_size = true;
  auto relaxed = make(dev, o);
  ASSERT_TRUE(relaxed->start().is_ok());
  EXPECT_EQ(relaxed->format().width, 640);
  EXPECT_EQ(relaxed->format().height, 480);
  dev.deliver(1);
  Frame f;
  ASSERT_TRUE(relaxed->next(&f, milliseconds(10)).is_ok());
  EXPECT_EQ(f.width, 640);
  EXPECT_EQ(f.height, 480);
}

TEST(V4l2Camera, MjpegFramesCarryTheirOwnSize) {
  FakeV4l2Device dev;
  dev.buffer_extra = 4096;  // room in the buffer beyond the sizeimage the driver promised
  V4l2CameraOptions o;
  o.format = PixelFormat::kMjpeg;
  o.width = 1920;
  o.height = 1080;
  auto cam = make(dev, o);
  ASSERT_TRUE(cam->start().is_ok());
  EXPECT_EQ(cam->format().row_stride, 0u);
  EXPECT_EQ(cam->format().max_frame_bytes, 1920u * 1080u / 2);
  dev.deliver(1, 12345);
  Frame f;
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  EXPECT_EQ(f.format, PixelFormat::kMjpeg);
  EXPECT_EQ(f.bytes_used, 12345u);
  ASSERT_TRUE(cam->release(&f).is_ok());
  // Larger than the sizeimage the driver promised: refused, and the older good frame comes out.
  dev.deliver(1, 1000);
  dev.deliver(1, 1920 * 1080 / 2 + 1);
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  EXPECT_EQ(f.bytes_used, 1000u);
  EXPECT_EQ(cam->stats().errors, 1u);
}

TEST(V4l2Camera, PaddedRowsAreReportedAsTheStride) {
  FakeV4l2Device dev;
  dev.offers = {{V4L2_PIX_FMT_NV12, {{640, 480}}}};
  dev.stride_pad = 64;
  V4l2CameraOptions o;
  o.format = PixelFormat::kNv12;
  auto cam = make(dev, o);
  ASSERT_TRUE(cam->start().is_ok());
  EXPECT_EQ(cam->format().row_stride, 704u);
  EXPECT_EQ(cam->format().max_frame_bytes, 704u * 480u + 704u * 240u);
  dev.deliver(1);
  Frame f;
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  EXPECT_EQ(f.row_stride, 704u);
}

TEST(V4l2Camera, CapabilityChecksNameTheNode) {
  {
    FakeV4l2Device dev;
    dev.caps = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
    const Status s = make(dev)->start();
    EXPECT_EQ(s.code(), StatusCode::kUnsupported);
    EXPECT_TRUE(contains(s.message(), "not a video capture node")) << s.message();
    EXPECT_EQ(dev.open_fds(), 0);
  }
  {
    FakeV4l2Device dev;
    dev.caps = V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_STREAMING;
    const Status s = make(dev)->start();
    EXPECT_TRUE(contains(s.message(), "multi-planar")) << s.message();
  }
  {
    FakeV4l2Device dev;
    dev.caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
    const Status s = make(dev)->start();
    EXPECT_TRUE(contains(s.message(), "no streaming")) << s.message();
  }
  {
    FakeV4l2Device dev;
    V4l2CameraOptions o;
    o.device = "/dev/video7";
    const Status s = make(dev, o)->start();
    EXPECT_EQ(s.code(), StatusCode::kNotFound);
    EXPECT_EQ(s.message(), "V4L2 '/dev/video7': no such device");
  }
  {
    FakeV4l2Device dev;
    dev.fail(Call::kOpen, EACCES);
    const Status s = make(dev)->start();
    EXPECT_TRUE(contains(s.message(), "permission denied")) << s.message();
  }
}

TEST(V4l2Camera, BufferCountIsWhatTheDriverGrants) {
  FakeV4l2Device dev;
  dev.grant_buffers = 6;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  EXPECT_EQ(cam->buffer_count(), 6);
  EXPECT_EQ(dev.queued_count(), 6);
  cam->stop();

  FakeV4l2Device scarce;
  scarce.grant_buffers = 1;
  const Status s = make(scarce)->start();
  EXPECT_EQ(s.code(), StatusCode::kResourceExhausted);
  EXPECT_TRUE(contains(s.message(), "granted 1 buffers")) << s.message();
  EXPECT_EQ(scarce.live_mappings(), 0);
  EXPECT_EQ(scarce.open_fds(), 0);
}

TEST(V4l2Camera, BadBuffersAreRequeuedAndCounted) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  dev.deliver(1);
  dev.deliver(1, 0, V4L2_BUF_FLAG_ERROR);  // newer, but damaged
  dev.deliver(1, 1000);                    // newer still, but short
  Frame f;
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  EXPECT_EQ(sequence_in(f), 0u);
  EXPECT_EQ(cam->stats().errors, 2u);
  EXPECT_EQ(cam->stats().dropped, 0u);
  EXPECT_EQ(dev.queued_count(), 3);
  ASSERT_TRUE(cam->release(&f).is_ok());
  EXPECT_EQ(dev.protocol_errors, 0);
}

TEST(V4l2Camera, HeldLimitAndReleaseAreChecked) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  dev.deliver(2);
  Frame f, g;
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  const Status s = cam->next(&g, milliseconds(10));
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_TRUE(contains(s.message(), "release one first")) << s.message();
  Frame copy = f;
  ASSERT_TRUE(cam->release(&f).is_ok());
  EXPECT_EQ(cam->release(&copy).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(cam->release(&f).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(dev.protocol_errors, 0);  // nothing was queued twice
}

TEST(V4l2Camera, OptionsAreChecked) {
  FakeV4l2Device dev;
  V4l2CameraOptions o;
  o.device = "/dev/video0";
  o.buffers = 1;
  EXPECT_EQ(V4l2Camera::create(o, dev).status().code(), StatusCode::kInvalidArgument);
  o.buffers = 4;
  o.max_held = 4;
  EXPECT_EQ(V4l2Camera::create(o, dev).status().code(), StatusCode::kInvalidArgument);
  o.max_held = 1;
  o.width = 0;
  EXPECT_EQ(V4l2Camera::create(o, dev).status().code(), StatusCode::kInvalidArgument);
  o.width = 640;
  o.device.clear();
  EXPECT_EQ(V4l2Camera::create(o, dev).status().code(), StatusCode::kInvalidArgument);
}

TEST(V4l2Camera, StopGivesEverythingBackAndCanStartAgain) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  dev.deliver(1);
  Frame f;
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  cam->stop();
  EXPECT_NE(std::find(dev.log.begin(), dev.log.end(), "STREAMOFF"), dev.log.end());
  EXPECT_EQ(dev.open_fds(), 0);
  EXPECT_EQ(dev.live_mappings(), 0);
  EXPECT_FALSE(dev.streaming());
  EXPECT_EQ(cam->release(&f).code(), StatusCode::kFailedPrecondition);
  cam->stop();  // idempotent
  ASSERT_TRUE(cam->start().is_ok());
  dev.deliver(1);
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());
  cam.reset();  // the destructor stops too
  EXPECT_EQ(dev.open_fds(), 0);
  EXPECT_EQ(dev.live_mappings(), 0);
  EXPECT_EQ(dev.protocol_errors, 0);
}

TEST(V4l2Camera, AReopenedDeviceMustOfferTheSameFormat) {
  FakeV4l2Device dev;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  dev.unplug();
  Frame f;
  EXPECT_EQ(cam->next(&f, milliseconds(10)).code(), StatusCode::kIoError);
  dev.offers = {{V4L2_PIX_FMT_YUYV, {{320, 240}}}};
  dev.replug();
  const Status s = cam->next(&f, milliseconds(100));
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_TRUE(contains(s.message(), "reopening failed")) << s.message();
  EXPECT_TRUE(contains(s.message(), "offers YUYV 320x240")) << s.message();
  EXPECT_EQ(cam->stats().reopens, 0u);
  EXPECT_EQ(dev.open_fds(), 0);
}

TEST(V4l2Camera, NoHeapAllocationPerFrame) {
  FakeV4l2Device dev;
  dev.log_enabled = false;
  auto cam = make(dev);
  ASSERT_TRUE(cam->start().is_ok());
  Frame f;
  dev.deliver(1);
  ASSERT_TRUE(cam->next(&f, milliseconds(10)).is_ok());  // warm-up
  ASSERT_TRUE(cam->release(&f).is_ok());
  const std::uint64_t before = testing::allocation_count();
  for (int i = 0; i < 200; ++i) {
    dev.deliver(1 + i % 3);  // with stale frames to drop every other time
    if (!cam->next(&f, milliseconds(10)).is_ok()) break;
    if (!cam->release(&f).is_ok()) break;
  }
  EXPECT_EQ(testing::allocation_count() - before, 0u);
  EXPECT_EQ(cam->stats().frames, 201u);
  EXPECT_GT(cam->stats().dropped, 100u);
}

}  // namespace
}  // namespace panonav
