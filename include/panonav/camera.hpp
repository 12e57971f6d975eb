// SPDX-License-Identifier: Apache-2.0
// A camera as the daemon sees it: start streaming, take the newest frame as a borrowed view of
// the backend's buffer (no copy), give it back, stop. Backends live in platform/ (V4L2,
// libcamera, replay of image folders and raw recordings); tests use tests/camera/mock_camera.hpp.
//
// Lifecycle: start() allocates every buffer the stream needs; next() and release() then do no
// heap allocation on the success path and make no system call but the dequeue/queue of driver
// buffers (and the poll that waits for them). stop() returns the buffers. A Camera is used from
// one thread at a time (the capture thread); a frame may be handed to another thread and
// released from there only if the caller orders those calls itself.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

#include "panonav/pixel_format.hpp"
#include "panonav/status.hpp"

namespace panonav {

// One captured frame. The pixels belong to the backend: the view is valid from the next() that
// filled it until the matching release() (or stop()), and must not be used after either.
struct Frame {
  const std::uint8_t* data = nullptr;
  std::size_t bytes_used = 0;  // bytes of `data` that hold the image (a JPEG's size for MJPEG)
  PixelFormat format = PixelFormat::kRgb24;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;     // bytes from one row to the next; 0 for MJPEG
  std::int64_t timestamp_ns = 0;  // capture time, CLOCK_MONOTONIC (steady_clock) nanoseconds
  std::uint64_t sequence = 0;     // the driver's frame counter; gaps mean frames were lost
  // Which backend buffer this is; release() reads it. Callers treat it as opaque.
  std::uint32_t slot = kNoSlot;

  static constexpr std::uint32_t kNoSlot = 0xFFFFFFFFu;
};

// What a started camera delivers; fixed from start() on (a reopened device must match it).
struct CameraFormat {
  PixelFormat format = PixelFormat::kRgb24;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;       // 0 for MJPEG
  std::size_t max_frame_bytes = 0;  // the largest Frame::bytes_used the backend can deliver
};

// Failure modes are counted rather than logged (the per-frame path does not log).
struct CameraStats {
  std::uint64_t frames = 0;    // frames handed out by next()
  std::uint64_t dropped = 0;   // older frames requeued unseen because a newer one was ready
  std::uint64_t timeouts = 0;  // next() calls that saw no frame within their timeout
  std::uint64_t reopens = 0;   // the device went away and was opened and streaming again
  std::uint64_t errors = 0;    // failed calls: I/O errors, corrupt buffers, failed reopens
};

// next() reports "no frame within the timeout" with this code of its own, so a caller tells a
// quiet camera from a broken one (or a frame file that vanished, NotFound) without parsing
// messages.
inline constexpr StatusCode kCameraTimeout = StatusCode::kDeadlineExceeded;
// A replay that has delivered its last frame (and does not loop) says so with this code.
inline constexpr StatusCode kCameraEndOfStream = StatusCode::kEndOfStream;

inline bool is_camera_timeout(const Status& s) {
  return s.code() == kCameraTimeout;
}
inline bool is_camera_end_of_stream(const Status& s) {
  return s.code() == kCameraEndOfStream;
}

class Camera {
 public:
  virtual ~Camera() = default;

  // Opens the device if needed, negotiates the format, allocates and queues every buffer and
  // starts streaming. Errors name the device and, for a refused format, what it offers.
  virtual Status start() = 0;

  // Waits up to `timeout` for a frame and fills *frame with the NEWEST one available: older
  // frames waiting in the driver are given back to it unseen and counted in stats().dropped.
  // The frame stays the caller's until release(). Errors: kCameraTimeout when no frame came in
  // time; kCameraEndOfStream at the end of a replay; FailedPrecondition when not started or
  // when the caller already holds max_held() frames; IoError while the device is gone (the
  // backend reopens it on later calls and counts that in stats().reopens).
  virtual Status next(Frame* frame, std::chrono::milliseconds timeout) = 0;

  // Gives the frame's buffer back to the backend (V4L2: queues it to the driver again) and
  // clears *frame. Releasing a frame that is not held is FailedPrecondition.
  virtual Status release(Frame* frame) = 0;

  // Stops streaming and frees the buffers; frames still held become invalid. Idempotent.
  virtual void stop() = 0;

  // Valid after a successful start().
  virtual CameraFormat format() const = 0;
  virtual CameraStats stats() const = 0;
  // How many frames a caller may hold at once (next() without release()).
  virtual int max_held() const { return 1; }
};

}  // namespace panonav
