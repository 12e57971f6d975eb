// SPDX-License-Identifier: Apache-2.0
// panonav's V4L2 backend against the kernel's vivid driver (the virtual video test driver),
// inside the VM of tests/vm/run-vm-tests.sh. The guest's /init loads vivid with one device and
// only its capture node (`modprobe vivid n_devs=1 node_types=0x1`), so /dev/video0 is vivid's
// webcam input: discrete sizes 320x180, 640x360, 640x480, ..., formats YUYV, NV12, RGB24 and
// more, no MJPEG. The backend runs on the real system calls (system_v4l2_sys()).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "linux/v4l2_camera.hpp"
#include "vm/vm_support.hpp"

namespace {

using namespace std::chrono_literals;
using panonav::Frame;
using panonav::PixelFormat;
using panonav::V4l2Camera;
using panonav::V4l2CameraOptions;

std::string device() {
  const char* d = std::getenv("PANONAV_VM_VIDEO");
  return d != nullptr ? d : "/dev/video0";
}

std::string vivid_args() {
  const char* a = std::getenv("PANONAV_VM_VIVID_ARGS");
  return a != nullptr ? a : "n_devs=1 node_types=0x1";
}

V4l2CameraOptions options(PixelFormat format, int w, int h) {
  V4l2CameraOptions o;
  o.device = device();
  o.format = format;
  o.width = w;
  o.height = h;
  o.buffers = 4;
  o.max_held = 1;
  return o;
}

std::unique_ptr<V4l2Camera> make(const V4l2CameraOptions& o) {
  auto c = V4l2Camera::create(o);
  EXPECT_TRUE(c.is_ok()) << c.status().to_string();
  return c.is_ok() ? std::move(*c) : nullptr;
}

// A second file handle on the device, for what the backend does not do itself (frame rate,
// vivid's controls). Closed at the end of the scope.
class Handle {
 public:
  Handle() : fd_(::open(device().c_str(), O_RDWR | O_CLOEXEC)) {}
  ~Handle() { close(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  int fd() const { return fd_; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

void set_frame_rate(int fps) {
  const std::string why = panonav::vm::set_frame_rate(device(), fps);
  ASSERT_TRUE(why.empty()) << why;
}

// The id of the control called `name`, 0 when the device has none.
std::uint32_t find_control(int fd, const char* name) {
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (::ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    if (std::strncmp(reinterpret_cast<const char*>(q.name), name, sizeof(q.name)) == 0) return q.id;
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  return 0;
}

std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

// A status for the console: vivid offers some 60 formats, all of which the refusal lists.
std::string shown(const panonav::Status& s) {
  const std::string t = s.to_string();
  return t.size() <= 240 ? t
                         : t.substr(0, 240) + " ... (" + std::to_string(t.size()) + " characters)";
}

// Takes the next frame, retrying on timeouts for up to `limit`.
panonav::Status next_frame(V4l2Camera& cam, Frame* f, std::chrono::milliseconds limit = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (true) {
    panonav::Status s = cam.next(f, 500ms);
    if (s.is_ok() || !panonav::is_camera_timeout(s) || std::chrono::steady_clock::now() >= end) {
      return s;
    }
  }
}

TEST(VividV4l2, DeviceIsVivid) {
  Handle h;
  ASSERT_GE(h.fd(), 0) << device() << ": " << std::strerror(errno);
  v4l2_capability cap{};
  ASSERT_EQ(::ioctl(h.fd(), VIDIOC_QUERYCAP, &cap), 0);
  EXPECT_STREQ(reinterpret_cast<const char*>(cap.driver), "vivid");
  std::printf("%s: driver %s, card '%s'\n", device().c_str(),
              reinterpret_cast<const char*>(cap.driver), reinterpret_cast<const char*>(cap.card));
}

// Each of YUYV, NV12 and RGB24 at two of vivid's webcam sizes: the driver agrees to exactly
// what was asked, and every frame has the size the negotiated format promises.
TEST(VividV4l2, NegotiatesYuyvNv12Rgb24AtTwoSizes) {
  set_frame_rate(30);
  const PixelFormat formats[] = {PixelFormat::kYuyv, PixelFormat::kNv12, PixelFormat::kRgb24};
  const int sizes[][2] = {{320, 180}, {640, 360}};
  for (PixelFormat fmt : formats) {
    for (const auto& sz : sizes) {
      SCOPED_TRACE(std::string(panonav::pixel_format_name(fmt)) + " " + std::to_string(sz[0]) +
                   "x" + std::to_string(sz[1]));
      auto cam = make(options(fmt, sz[0], sz[1]));
      ASSERT_TRUE(cam);
      ASSERT_TRUE(cam->start().is_ok());
      const panonav::CameraFormat cf = cam->format();
      EXPECT_EQ(cf.format, fmt);
      EXPECT_EQ(cf.width, sz[0]);
      EXPECT_EQ(cf.height, sz[1]);
      const std::size_t bpp = fmt == PixelFormat::kRgb24 ? 3 : fmt == PixelFormat::kYuyv ? 2 : 1;
      EXPECT_GE(cf.row_stride, static_cast<std::size_t>(sz[0]) * bpp);
      EXPECT_GE(cam->buffer_count(), 2);
      for (int i = 0; i < 5; ++i) {
        Frame f;
        const panonav::Status s = next_frame(*cam, &f);
        ASSERT_TRUE(s.is_ok()) << s.to_string();
        EXPECT_EQ(f.format, fmt);
        EXPECT_EQ(f.width, sz[0]);
        EXPECT_EQ(f.height, sz[1]);
        EXPECT_GE(f.bytes_used, cf.max_frame_bytes);
        ASSERT_TRUE(cam->release(&f).is_ok());
      }
      cam->stop();
    }
  }
}

// 120 frames through the mmap ring: capture stamps strictly increase on CLOCK_MONOTONIC and lie
// in the past, sequence numbers increase, and the picture changes (vivid draws a running time
// stamp and frame counter over its test pattern).
TEST(VividV4l2, Streams120FramesMonotonicTimestampsChangingContent) {
  set_frame_rate(30);
  auto cam = make(options(PixelFormat::kYuyv, 640, 360));
  ASSERT_TRUE(cam);
  ASSERT_TRUE(cam->start().is_ok());
  constexpr int kFrames = 120;
  constexpr std::int64_t kPeriodNs = 1'000'000'000 / 30;
  std::int64_t lead_max = INT64_MIN;
  std::int64_t first_ts = 0, last_ts = 0;
  std::uint64_t last_seq = 0, last_hash = 0;
  int changed = 0;
  for (int i = 0; i < kFrames; ++i) {
    Frame f;
    const panonav::Status s = next_frame(*cam, &f);
    ASSERT_TRUE(s.is_ok()) << "frame " << i << ": " << s.to_string();
    // vivid stamps a frame with its ideal end-of-frame time (stream start + n frame periods +
    // 9/10 of a period), computed, not read from the clock; it hands the frame out at about
    // the start of that period, so the stamp may lead the clock by up to one period.
    const std::int64_t now = panonav::vm::monotonic_ns();
    lead_max = std::max(lead_max, f.timestamp_ns - now);
    EXPECT_LE(f.timestamp_ns, now + kPeriodNs * 3 / 2) << "frame " << i << " stamped ahead";
    EXPECT_LT(now - f.timestamp_ns, 2'000'000'000) << "frame " << i << " stamped >2 s ago";
    const std::uint64_t h = fnv1a(f.data, f.bytes_used);
    if (i > 0) {
      EXPECT_GT(f.timestamp_ns, last_ts) << "frame " << i;
      EXPECT_GT(f.sequence, last_seq) << "frame " << i;
      changed += h != last_hash;
    } else {
      first_ts = f.timestamp_ns;
    }
    last_ts = f.timestamp_ns;
    last_seq = f.sequence;
    last_hash = h;
    ASSERT_TRUE(cam->release(&f).is_ok());
  }
  const panonav::CameraStats st = cam->stats();
  const double secs = static_cast<double>(last_ts - first_ts) / 1e9;
  std::printf(
      "%d frames in %.2f s (%.1f fps), driver sequence %llu, dropped %llu, %d of %d "
      "consecutive frames differ; stamps lead the clock by at most %.1f ms\n",
      kFrames, secs, (kFrames - 1) / secs, static_cast<unsigned long long>(last_seq),
      static_cast<unsigned long long>(st.dropped), changed, kFrames - 1,
      static_cast<double>(lead_max) / 1e6);
  EXPECT_EQ(st.frames, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.errors, 0u);
  // Every frame carries a new time stamp in its overlay; allow a few identical ones in case
  // the overlay's resolution is coarser than the frame interval.
  EXPECT_GE(changed, (kFrames - 1) * 9 / 10);
  cam->stop();
}

// A consumer slower than the camera gets the newest finished buffer; the older ones go back to
// the driver unseen and are counted.
TEST(VividV4l2, SlowConsumerGetsNewestFrameDropsCounted) {
  set_frame_rate(30);
  auto cam = make(options(PixelFormat::kYuyv, 320, 180));
  ASSERT_TRUE(cam);
  ASSERT_TRUE(cam->start().is_ok());
  Frame f;
  ASSERT_TRUE(next_frame(*cam, &f).is_ok());
  std::uint64_t seq = f.sequence;
  ASSERT_TRUE(cam->release(&f).is_ok());
  std::uint64_t dropped_total = 0;
  for (int round = 0; round < 3; ++round) {
    const std::uint64_t before = cam->stats().dropped;
    // Long enough at 30 fps for the driver to fill every queued buffer.
    std::this_thread::sleep_for(600ms);
    ASSERT_TRUE(next_frame(*cam, &f).is_ok());
    const std::uint64_t dropped = cam->stats().dropped - before;
    std::printf(
        "round %d: slept 600 ms, got sequence %llu (previous %llu), dropped %llu of %d "
        "buffers\n",
        round, static_cast<unsigned long long>(f.sequence), static_cast<unsigned long long>(seq),
        static_cast<unsigned long long>(dropped), cam->buffer_count());
    EXPECT_GE(dropped, 1u);
    EXPECT_LE(dropped, static_cast<std::uint64_t>(cam->buffer_count() - 1));
    // The newest of the finished buffers: at least `dropped` frames after the previous one.
    EXPECT_GE(f.sequence, seq + dropped + 1);
    seq = f.sequence;
    dropped_total += dropped;
    ASSERT_TRUE(cam->release(&f).is_ok());
  }
  // Taken promptly, the next frame follows directly.
  ASSERT_TRUE(next_frame(*cam, &f).is_ok());
  EXPECT_GT(f.sequence, seq);
  ASSERT_TRUE(cam->release(&f).is_ok());
  EXPECT_GE(cam->stats().dropped, dropped_total);
  cam->stop();
}

// A format vivid does not have (MJPEG), and a size it does not have, are refused with a message
// that names the device, what was asked and what it offers; with accept_driver_size the size
// the driver picked is taken and reported. A second streamer is told the device is busy.
TEST(VividV4l2, RefusesUnsupportedFormatAndSizeClearly) {
  {
    auto cam = make(options(PixelFormat::kMjpeg, 640, 360));
    ASSERT_TRUE(cam);
    const panonav::Status s = cam->start();
    std::printf("MJPEG: %s\n", shown(s).c_str());
    ASSERT_FALSE(s.is_ok());
    EXPECT_EQ(s.code(), panonav::StatusCode::kUnsupported);
    const std::string& m = s.message();
    EXPECT_NE(m.find(device()), std::string::npos) << m;
    EXPECT_NE(m.find("mjpeg"), std::string::npos) << m;
    EXPECT_NE(m.find("the device offers"), std::string::npos) << m;
    EXPECT_NE(m.find("YUYV"), std::string::npos) << m;
  }
  {
    auto cam = make(options(PixelFormat::kYuyv, 333, 111));
    ASSERT_TRUE(cam);
    const panonav::Status s = cam->start();
    std::printf("333x111: %s\n", shown(s).c_str());
    ASSERT_FALSE(s.is_ok());
    EXPECT_EQ(s.code(), panonav::StatusCode::kUnsupported);
    EXPECT_NE(s.message().find("333x111"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("the driver offers"), std::string::npos) << s.message();
  }
  {
    V4l2CameraOptions o = options(PixelFormat::kYuyv, 333, 111);
    o.accept_driver_size = true;
    auto cam = make(o);
    ASSERT_TRUE(cam);
    const panonav::Status s = cam->start();
    ASSERT_TRUE(s.is_ok()) << s.to_string();
    std::printf("333x111 with accept_driver_size: streaming %dx%d\n", cam->format().width,
                cam->format().height);
    EXPECT_NE(cam->format().width, 333);
    Frame f;
    ASSERT_TRUE(next_frame(*cam, &f).is_ok());
    EXPECT_EQ(f.width, cam->format().width);
    ASSERT_TRUE(cam->release(&f).is_ok());

    auto second = make(options(PixelFormat::kYuyv, 640, 360));
    ASSERT_TRUE(second);
    const panonav::Status busy = second->start();
    std::printf("second streamer: %s\n", busy.to_string().c_str());
    EXPECT_FALSE(busy.is_ok());
    EXPECT_NE(busy.message().find("busy"), std::string::npos) << busy.message();
    cam->stop();
  }
}

// Unplug and replug. vivid's "Disconnect" control makes the device act as a USB camera pulled
// out: every call on it fails with ENODEV. The backend says so once, closes the device, and
// reopens with backoff. While the device is gone the module is also unloaded (rmmod removes
// /dev/video0) and loaded again, so the reopen finds a new instance of the driver.
TEST(VividV4l2, SurvivesDisconnectAndDriverReload) {
  set_frame_rate(30);
  V4l2CameraOptions o = options(PixelFormat::kYuyv, 320, 180);
  o.reopen_initial = 50ms;
  o.reopen_max = 400ms;
  auto cam = make(o);
  ASSERT_TRUE(cam);
  ASSERT_TRUE(cam->start().is_ok());
  Frame f;
  ASSERT_TRUE(next_frame(*cam, &f).is_ok());
  ASSERT_TRUE(cam->release(&f).is_ok());

  // An open file handle holds the module: rmmod is refused while the camera streams.
  const panonav::vm::Ran busy = panonav::vm::sh("rmmod vivid");
  std::printf("rmmod while streaming: exit %d: %s", busy.code, busy.out.c_str());
  EXPECT_NE(busy.code, 0);

  {
    Handle h;
    ASSERT_GE(h.fd(), 0);
    const std::uint32_t id = find_control(h.fd(), "Disconnect");
    ASSERT_NE(id, 0u) << "vivid has no 'Disconnect' control (loaded with no_error_inj=1?)";
    v4l2_control c{id, 1};
    ASSERT_EQ(::ioctl(h.fd(), VIDIOC_S_CTRL, &c), 0) << std::strerror(errno);
  }
  panonav::Status s = cam->next(&f, 1000ms);
  std::printf("after disconnect: %s\n", s.to_string().c_str());
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), panonav::StatusCode::kIoError);
  EXPECT_NE(s.message().find("device lost"), std::string::npos) << s.message();
  EXPECT_FALSE(cam->connected());

  // The backend closed its handle, so nothing holds the module now.
  const panonav::vm::Ran rm = panonav::vm::sh("rmmod vivid");
  ASSERT_EQ(rm.code, 0) << rm.out;
  EXPECT_NE(::access(device().c_str(), F_OK), 0) << device() << " still there after rmmod";

  // Gone for 1.5 s: every call fails with IoError within its timeout, and the backoff keeps the
  // reopen attempts few (50, 100, 200, 400, 400 ... ms apart), not one per call.
  const std::uint64_t errors_before = cam->stats().errors;
  const auto gone_until = std::chrono::steady_clock::now() + 1500ms;
  int calls = 0;
  while (std::chrono::steady_clock::now() < gone_until) {
    const auto t0 = std::chrono::steady_clock::now();
    s = cam->next(&f, 100ms);
    const auto took = std::chrono::steady_clock::now() - t0;
    ++calls;
    ASSERT_FALSE(s.is_ok());
    EXPECT_EQ(s.code(), panonav::StatusCode::kIoError) << s.to_string();
    EXPECT_LT(took, 600ms) << "next(100 ms) took too long while the device was gone";
  }
  const std::uint64_t attempts = cam->stats().errors - errors_before;
  std::printf("while unloaded: %d calls, %llu failed reopen attempts, last: %s\n", calls,
              static_cast<unsigned long long>(attempts), s.to_string().c_str());
  EXPECT_GE(attempts, 2u);
  EXPECT_LE(attempts, 8u);

  const panonav::vm::Ran mod = panonav::vm::sh("modprobe vivid " + vivid_args());
  ASSERT_EQ(mod.code, 0) << mod.out;
  set_frame_rate(30);
  // The backend reopens on a later next(); until its backoff expires those still fail.
  const auto back_by = std::chrono::steady_clock::now() + 15s;
  do {
    s = cam->next(&f, 500ms);
  } while (!s.is_ok() && std::chrono::steady_clock::now() < back_by);
  ASSERT_TRUE(s.is_ok()) << s.to_string();
  EXPECT_TRUE(cam->connected());
  EXPECT_EQ(cam->stats().reopens, 1u);
  EXPECT_EQ(f.width, 320);
  EXPECT_EQ(f.height, 180);
  ASSERT_TRUE(cam->release(&f).is_ok());
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(next_frame(*cam, &f).is_ok());
    ASSERT_TRUE(cam->release(&f).is_ok());
  }
  std::printf("reopened: %llu reopen(s), %llu frames, %llu errors in all\n",
              static_cast<unsigned long long>(cam->stats().reopens),
              static_cast<unsigned long long>(cam->stats().frames),
              static_cast<unsigned long long>(cam->stats().errors));
  cam->stop();
}

}  // namespace
