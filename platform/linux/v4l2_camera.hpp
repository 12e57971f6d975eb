// SPDX-License-Identifier: Apache-2.0
// Camera on a V4L2 capture device (UVC webcams, CSI bridges, vivid) with mmap streaming.
//
// start(): open the path (a /dev/videoN or a /dev/v4l/by-id/... symlink), check VIDIOC_QUERYCAP,
// negotiate format and size with VIDIOC_S_FMT and check what the driver chose, request a fixed
// number of buffers, map and queue them, stream on. next(): poll with the timeout, dequeue every
// finished buffer, keep the newest and queue the older ones again (counted as dropped). When the
// device goes away (ENODEV, ENXIO, EIO) next() says so once, closes it, and later calls reopen
// the same path with exponential backoff; the by-id path finds the camera again even if it comes
// back as another /dev/videoN. Every system call goes through V4l2Sys.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "linux/v4l2_sys.hpp"
#include "panonav/camera.hpp"
#include "panonav/status.hpp"

struct v4l2_buffer;

namespace panonav {

struct V4l2CameraOptions {
  std::string device;  // "/dev/video0" or "/dev/v4l/by-id/usb-...-video-index0"
  PixelFormat format = PixelFormat::kYuyv;
  int width = 640;
  int height = 480;
  int buffers = 4;   // driver buffers, 2..V4l2Camera::kMaxBuffers
  int max_held = 1;  // frames the caller may hold at once; fewer than `buffers`
  // Take the size the driver picks instead of refusing it (format() tells what it is).
  bool accept_driver_size = false;
  std::chrono::milliseconds reopen_initial{50};  // first wait after the device went away
  std::chrono::milliseconds reopen_max{2000};    // the backoff doubles up to this
};

class V4l2Camera final : public Camera {
 public:
  static constexpr int kMaxBuffers = 32;

  // Checks the options; opens nothing until start(). `sys` must outlive the camera.
  static Result<std::unique_ptr<V4l2Camera>> create(V4l2CameraOptions options,
                                                    V4l2Sys& sys = system_v4l2_sys());
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  Status start() override;
  Status next(Frame* frame, std::chrono::milliseconds timeout) override;
  Status release(Frame* frame) override;
  void stop() override;
  CameraFormat format() const override { return format_; }
  CameraStats stats() const override { return stats_; }
  int max_held() const override { return options_.max_held; }

  // False between losing the device and reopening it.
  bool connected() const { return fd_ >= 0 && !lost_; }
  // Buffers the driver granted (it may give more than asked for).
  int buffer_count() const { return buffer_count_; }

 private:
  struct Buffer {
    void* address = nullptr;
    std::size_t length = 0;
    bool held = false;
  };

  V4l2Camera(V4l2CameraOptions options, V4l2Sys& sys);
  Status open_device();
  Status check_capabilities();
  Status negotiate_format();
  Status map_buffers();
  void close_device();
  Status reopen(std::int64_t deadline_ns);
  Status lose(const char* call, int err);
  Status requeue(std::uint32_t index);
  // Dequeues all finished buffers; *got tells whether *frame was filled with the newest.
  Status take_newest(Frame* frame, bool* got);
  bool usable(const v4l2_buffer& b) const;
  int xioctl(unsigned long request, void* arg);
  std::string where() const;

  V4l2CameraOptions options_;
  V4l2Sys& sys_;
  int fd_ = -1;
  bool streaming_ = false;
  bool started_ = false;
  bool lost_ = false;
  bool have_format_ = false;  // format_ was set by the first negotiation since start()
  int held_ = 0;
  std::int64_t backoff_ns_ = 0;
  std::int64_t next_reopen_ns_ = 0;
  std::string card_;
  std::array<Buffer, kMaxBuffers> buffers_{};
  int buffer_count_ = 0;
  CameraFormat format_;
  CameraStats stats_;
};

}  // namespace panonav
