// SPDX-License-Identifier: Apache-2.0
// A scripted Camera for tests of whatever consumes frames (the daemon, the pipeline): a test
// lists what next() does call by call (a frame, a timeout, an unplug that lasts some calls and
// then "reopens", an end of stream) and checks how the consumer reacts. It keeps the Camera
// contract strictly (start before next, at most max_held frames held, release only what is
// held) and, like the real backends, allocates its buffers in start() and nothing per frame:
// a consumer's zero-allocation test can run on it. Header-only; include "camera/mock_camera.hpp".
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <thread>
#include <utility>
#include <vector>

#include "panonav/camera.hpp"

namespace panonav_test {

class MockCamera : public panonav::Camera {
 public:
  enum class Kind : std::uint8_t { kFrame, kTimeout, kUnplug, kEnd, kFail, kStall };

  struct Step {
    Kind kind = Kind::kFrame;
    std::int64_t timestamp_ns = 0;
    std::uint8_t fill = 0;       // every byte of the frame, unless `pixels` >= 0
    int pixels = -1;             // index into the stored pixel buffers
    std::uint32_t stale = 0;     // frames the "driver" dropped for this one (stats().dropped)
    std::size_t bytes_used = 0;  // 0: the format's max_frame_bytes
    panonav::Status status;      // kFail: what next() returns
    int stall_ms = 0;            // kStall: how long next() blocks before it times out
  };

  static Step step(Kind kind) {
    Step s;
    s.kind = kind;
    return s;
  }

  // The default format is a small RGB24 panorama.
  static panonav::CameraFormat rgb24(int width, int height) {
    panonav::CameraFormat f;
    f.format = panonav::PixelFormat::kRgb24;
    f.width = width;
    f.height = height;
    f.row_stride = static_cast<std::size_t>(width) * 3;
    f.max_frame_bytes = f.row_stride * static_cast<std::size_t>(height);
    return f;
  }

  explicit MockCamera(panonav::CameraFormat format = rgb24(64, 32), int max_held = 1)
      : format_(format), max_held_(max_held) {}

  // --- the script ----------------------------------------------------------------------------
  // A frame whose bytes all equal `fill` (by default the low byte of its sequence number).
  MockCamera& frame(std::int64_t timestamp_ns, int fill = -1, std::uint32_t stale = 0) {
    Step s;
    s.timestamp_ns = timestamp_ns;
    s.fill = static_cast<std::uint8_t>(fill >= 0 ? fill : next_sequence_hint_ & 0xFF);
    s.stale = stale;
    next_sequence_hint_ += 1 + stale;
    script_.push_back(s);
    return *this;
  }
  // `n` frames `interval_ns` apart from `first_ns`.
  MockCamera& frames(int n, std::int64_t first_ns, std::int64_t interval_ns) {
    for (int i = 0; i < n; ++i) frame(first_ns + i * interval_ns);
    return *this;
  }
  // A frame with the given bytes (at most max_frame_bytes; an MJPEG frame may be shorter).
  MockCamera& frame_with(std::int64_t timestamp_ns, std::vector<std::uint8_t> bytes) {
    Step s;
    s.timestamp_ns = timestamp_ns;
    s.pixels = static_cast<int>(pixels_.size());
    s.bytes_used = bytes.size();
    pixels_.push_back(std::move(bytes));
    next_sequence_hint_ += 1;
    script_.push_back(s);
    return *this;
  }
  // Stores pixels once for frame_of(): long scripts reuse a few images without a copy each.
  int add_pixels(std::vector<std::uint8_t> bytes) {
    pixels_.push_back(std::move(bytes));
    return static_cast<int>(pixels_.size()) - 1;
  }
  // A frame with stored pixels `index`; `bytes_used` of them (0: all).
  MockCamera& frame_of(std::int64_t timestamp_ns, int index, std::size_t bytes_used = 0) {
    Step s;
    s.timestamp_ns = timestamp_ns;
    s.pixels = index;
    s.bytes_used = bytes_used != 0 ? bytes_used : pixels_[static_cast<std::size_t>(index)].size();
    next_sequence_hint_ += 1;
    script_.push_back(s);
    return *this;
  }
  MockCamera& timeout(int n = 1) {
    for (int i = 0; i < n; ++i) script_.push_back(step(Kind::kTimeout));
    return *this;
  }
  // The device goes away: the next `calls` next() calls fail with IoError, then it is back
  // (stats().reopens counts it) and the script goes on.
  MockCamera& unplug(int calls = 1) {
    for (int i = 0; i < calls; ++i) script_.push_back(step(Kind::kUnplug));
    return *this;
  }
  MockCamera& end() {
    script_.push_back(step(Kind::kEnd));
    return *this;
  }
  // next() fails once with `status` (a bad frame as DataLoss, EIO, ENODEV, EAGAIN as IoError
  // with that reason, ...), counted in stats().errors; the script goes on after it.
  MockCamera& fail(panonav::Status status) {
    Step s = step(Kind::kFail);
    s.status = std::move(status);
    script_.push_back(std::move(s));
    return *this;
  }
  // A driver that hangs: next() blocks for `ms` and then reports a timeout.
  MockCamera& stall(int ms) {
    Step s = step(Kind::kStall);
    s.stall_ms = ms;
    script_.push_back(std::move(s));
    return *this;
  }
  // After the script: kEnd (the default) or endless timeouts.
  bool timeout_when_done = false;
  // start() fails with this when set (e.g. a device that is not there).
  panonav::Status start_error;

  // --- what the test reads back -------------------------------------------------------------
  int starts = 0;
  int stops = 0;
  int releases = 0;
  int held() const { return held_; }
  bool started() const { return started_; }
  std::size_t steps_left() const { return script_.size() - cursor_; }

  // --- Camera ---------------------------------------------------------------------------------
  panonav::Status start() override {
    if (started_) return panonav::failed_precondition("mock: started twice");
    if (!start_error.is_ok()) return start_error;
    ++starts;
    buffers_.assign(static_cast<std::size_t>(max_held_),
                    std::vector<std::uint8_t>(format_.max_frame_bytes));
    in_use_.assign(static_cast<std::size_t>(max_held_), false);
    started_ = true;
    return panonav::Status::ok();
  }

  // The messages are short enough for the small-string buffer: no allocation even for them.
  panonav::Status next(panonav::Frame* frame, std::chrono::milliseconds) override {
    if (!started_) return panonav::failed_precondition("mock: no start");
    if (held_ >= max_held_) return panonav::failed_precondition("mock: all held");
    if (cursor_ == script_.size()) {
      if (timeout_when_done) {
        ++stats_.timeouts;
        return {panonav::kCameraTimeout, "mock: timeout"};
      }
      return {panonav::kCameraEndOfStream, "mock: end"};
    }
    const Step& s = script_[cursor_++];
    if (s.kind != Kind::kUnplug && unplugged_) {
      unplugged_ = false;
      ++stats_.reopens;
    }
    switch (s.kind) {
      case Kind::kTimeout:
        ++stats_.timeouts;
        return {panonav::kCameraTimeout, "mock: timeout"};
      case Kind::kUnplug:
        unplugged_ = true;
        ++stats_.errors;
        return panonav::io_error("mock: unplugged");
      case Kind::kEnd:
        return {panonav::kCameraEndOfStream, "mock: end"};
      case Kind::kFail:
        ++stats_.errors;
        return s.status;
      case Kind::kStall:
        std::this_thread::sleep_for(std::chrono::milliseconds(s.stall_ms));
        ++stats_.timeouts;
        return {panonav::kCameraTimeout, "mock: stalled"};
      case Kind::kFrame:
        break;
    }
    std::uint32_t slot = 0;
    while (in_use_[slot]) ++slot;
    std::vector<std::uint8_t>& buf = buffers_[slot];
    std::size_t used = s.bytes_used != 0 ? s.bytes_used : format_.max_frame_bytes;
    if (s.pixels >= 0) {
      const std::vector<std::uint8_t>& px = pixels_[static_cast<std::size_t>(s.pixels)];
      used = std::min(px.size(), buf.size());
      if (s.bytes_used != 0) used = std::min(used, s.bytes_used);
      std::memcpy(buf.data(), px.data(), used);
    } else {
      std::memset(buf.data(), s.fill, buf.size());
    }
    in_use_[slot] = true;
    ++held_;
    sequence_ += s.stale;
    stats_.dropped += s.stale;
    ++stats_.frames;
    frame->data = buf.data();
    frame->bytes_used = used;
    frame->format = format_.format;
    frame->width = format_.width;
    frame->height = format_.height;
    frame->row_stride = format_.row_stride;
    frame->timestamp_ns = s.timestamp_ns;
    frame->sequence = sequence_++;
    frame->slot = slot;
    return panonav::Status::ok();
  }

  panonav::Status release(panonav::Frame* frame) override {
    if (frame == nullptr || frame->slot >= in_use_.size() || !in_use_[frame->slot]) {
      return panonav::failed_precondition("mock: not held");
    }
    in_use_[frame->slot] = false;
    --held_;
    ++releases;
    *frame = panonav::Frame{};
    return panonav::Status::ok();
  }

  void stop() override {
    if (started_) ++stops;
    started_ = false;
    held_ = 0;
    in_use_.assign(in_use_.size(), false);
  }

  panonav::CameraFormat format() const override { return format_; }
  panonav::CameraStats stats() const override { return stats_; }
  int max_held() const override { return max_held_; }

 private:
  panonav::CameraFormat format_;
  int max_held_;
  std::vector<Step> script_;
  std::vector<std::vector<std::uint8_t>> pixels_;
  std::vector<std::vector<std::uint8_t>> buffers_;
  std::vector<bool> in_use_;
  std::size_t cursor_ = 0;
  std::uint64_t sequence_ = 0;
  std::uint64_t next_sequence_hint_ = 0;
  int held_ = 0;
  bool started_ = false;
  bool unplugged_ = false;
  panonav::CameraStats stats_;
};

}  // namespace panonav_test
