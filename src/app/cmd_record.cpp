// SPDX-License-Identifier: Apache-2.0
// `panonav record --device /dev/videoN --frames K --out FILE [--format yuyv|nv12|rgb24|mjpeg]
// [--width W --height H] [--buffers N]`: captures K frames from a V4L2 camera into a raw
// recording (docs/CAMERA.md) that `RecordingCamera` plays back bit for bit. The device may be
// unplugged and come back while recording; Ctrl-C ends early with a complete file of the frames
// so far. Errors name the device or the file.
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "linux/v4l2_camera.hpp"
#include "replay/recording_writer.hpp"

namespace panonav::app {
namespace {

// Short waits, so that Ctrl-C (whose EINTR the camera retries) ends the loop promptly; a camera
// that fails this many waits in a row (10 s of nothing) is given up on.
constexpr std::chrono::milliseconds kFrameTimeout{200};
constexpr int kMaxFailuresInARow = 50;

volatile std::sig_atomic_t g_interrupted = 0;

void on_interrupt(int) {
  g_interrupted = 1;
}

Result<V4l2CameraOptions> camera_options(const Args& args) {
  V4l2CameraOptions o;
  o.device = args.get("device");
  const std::string format = args.get("format");
  if (!parse_pixel_format(format.c_str(), &o.format)) {
    return invalid_argument("--format '" + format + "': use yuyv, nv12, rgb24 or mjpeg");
  }
  PANONAV_ASSIGN_OR_RETURN(o.width, args.get_int("width"));
  PANONAV_ASSIGN_OR_RETURN(o.height, args.get_int("height"));
  PANONAV_ASSIGN_OR_RETURN(o.buffers, args.get_int("buffers"));
  return o;
}

// Captures until `frames` are written, a failure repeats kMaxFailuresInARow times, or Ctrl-C.
Status capture(Camera& camera, replay::RecordingWriter& writer, int frames,
               const std::string& device) {
  int failures = 0;
  Status last;
  while (writer.frames_written() < static_cast<std::uint64_t>(frames) && g_interrupted == 0) {
    Frame f;
    const Status s = camera.next(&f, kFrameTimeout);
    if (!s.is_ok()) {
      // Timeouts and a lost device (which the camera reopens) may pass; anything else not.
      if (!is_camera_timeout(s) && s.code() != StatusCode::kIoError) return s;
      last = s;
      if (++failures == kMaxFailuresInARow) {
        return Status(s.code(), "giving up on '" + device + "' after " + std::to_string(failures) +
                                    " failures in a row: " + last.message());
      }
      continue;
    }
    failures = 0;
    const Status written = writer.write(f);
    const Status released = camera.release(&f);
    PANONAV_RETURN_IF_ERROR(written);
    PANONAV_RETURN_IF_ERROR(released);
  }
  return Status::ok();
}

}  // namespace

int cmd_record(const Args& args) {
  auto frames = args.get_int("frames");
  if (!frames) return fail(frames.status());
  auto options = camera_options(args);
  if (!options) return fail(options.status());
  const std::string device = options->device;
  const std::string out = args.get("out");

  auto camera = V4l2Camera::create(*options);
  if (!camera) return fail(camera.status());
  const Status started = (*camera)->start();
  if (!started.is_ok()) return fail(started);
  auto writer = replay::RecordingWriter::create(out, (*camera)->format());
  if (!writer) return fail(writer.status());

  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const Status captured = capture(**camera, **writer, *frames, device);
  (*camera)->stop();
  // Closed even after a failure, so that the frames captured so far form a valid recording.
  const Status closed = (*writer)->close();
  const CameraFormat f = (*camera)->format();
  const CameraStats st = (*camera)->stats();
  std::printf(
      "recorded %llu frames (%s %dx%d, stride %zu) from %s to %s; dropped %llu, "
      "timeouts %llu, reopens %llu, errors %llu\n",
      static_cast<unsigned long long>((*writer)->frames_written()), pixel_format_name(f.format),
      f.width, f.height, f.row_stride, device.c_str(), out.c_str(),
      static_cast<unsigned long long>(st.dropped), static_cast<unsigned long long>(st.timeouts),
      static_cast<unsigned long long>(st.reopens), static_cast<unsigned long long>(st.errors));
  if (!captured.is_ok()) return fail(captured);
  if (!closed.is_ok()) return fail(closed);
  return 0;
}

}  // namespace panonav::app
