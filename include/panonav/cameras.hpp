// SPDX-License-Identifier: Apache-2.0
// Opening a camera from a configuration struct: every backend panonav has (V4L2, libcamera,
// replay of a folder of PNG/JPEG frames, replay of a raw `panonav record` recording) behind the
// Camera interface of panonav/camera.hpp. The daemon opens its camera through this too.
#pragma once

#include <memory>
#include <string>

#include "panonav/camera.hpp"
#include "panonav/pixel_format.hpp"
#include "panonav/status.hpp"

namespace panonav {

enum class CameraBackend : std::uint8_t {
  kV4l2,       // a V4L2 capture device (UVC webcams, most 360 cameras over USB)
  kLibcamera,  // a libcamera camera (Raspberry Pi and other CSI sensors); needs a build with it
  kReplay,     // a folder of PNG/JPEG frames, in name order (docs/CAMERA.md, "Replay")
  kRecording,  // a raw recording made by `panonav record`
};

// "v4l2", "libcamera", "replay", "recording": the spellings of the daemon's camera.backend.
const char* camera_backend_name(CameraBackend backend);

struct CameraOptions {
  CameraBackend backend = CameraBackend::kV4l2;
  // v4l2: the device path; libcamera: the camera id ("" = the first); replay: the folder;
  // recording: the recording file.
  std::string device = "/dev/video0";
  PixelFormat format = PixelFormat::kYuyv;  // v4l2 and libcamera
  int width = 1920;                         // v4l2 and libcamera
  int height = 960;
  int buffers = 4;  // driver buffers (v4l2 and libcamera)
  // Replay backends only.
  bool loop = false;            // start again after the last frame
  bool realtime_pacing = true;  // false: as fast as the caller takes frames
  double fps = 30.0;            // image folders without a timestamps file
};

// The camera, opened but not started. Errors name the device: NotFound (no such device, folder
// or file), Unsupported (libcamera in a build without it), InvalidArgument (bad options).
Result<std::unique_ptr<Camera>> open_camera(const CameraOptions& options);

// True for backends whose Frame::timestamp_ns is CLOCK_MONOTONIC capture time (the live ones);
// replays stamp frames with their recorded or paced times.
bool camera_clock_is_monotonic(CameraBackend backend);

}  // namespace panonav
