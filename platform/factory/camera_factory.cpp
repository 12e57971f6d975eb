// SPDX-License-Identifier: Apache-2.0
// The one place that picks a camera backend (panonav/cameras.hpp).
#include "panonav/cameras.hpp"
#include "replay/image_folder_camera.hpp"
#include "replay/recording_camera.hpp"
#if defined(__linux__)
#include "linux/v4l2_camera.hpp"
#endif
#ifdef PANONAV_HAVE_LIBCAMERA
#include "linux/libcamera_camera.hpp"
#endif

namespace panonav {
namespace {

template <typename T>
Result<std::unique_ptr<Camera>> as_camera(Result<std::unique_ptr<T>> r) {
  if (!r) return r.status();
  return std::unique_ptr<Camera>(std::move(*r));
}

replay::ReplayOptions replay_options(const CameraOptions& c) {
  replay::ReplayOptions o;
  o.pacing = c.realtime_pacing ? replay::ReplayPacing::kRealTime : replay::ReplayPacing::kFastest;
  o.loop = c.loop;
  return o;
}

// The live backends' options have the same stream fields (V4l2CameraOptions, LibcameraOptions).
template <typename LiveOptions>
LiveOptions live_options(const CameraOptions& c) {
  LiveOptions o;
  o.format = c.format;
  o.width = c.width;
  o.height = c.height;
  o.buffers = c.buffers;
  return o;
}

}  // namespace

const char* camera_backend_name(CameraBackend backend) {
  switch (backend) {
    case CameraBackend::kV4l2:
      return "v4l2";
    case CameraBackend::kLibcamera:
      return "libcamera";
    case CameraBackend::kReplay:
      return "replay";
    case CameraBackend::kRecording:
      return "recording";
  }
  return "unknown";
}

bool camera_clock_is_monotonic(CameraBackend backend) {
  return backend == CameraBackend::kV4l2 || backend == CameraBackend::kLibcamera;
}

Result<std::unique_ptr<Camera>> open_camera(const CameraOptions& c) {
  switch (c.backend) {
    case CameraBackend::kV4l2: {
#if defined(__linux__)
      auto o = live_options<V4l2CameraOptions>(c);
      o.device = c.device;
      return as_camera(V4l2Camera::create(o));
#else
      return unsupported("camera backend v4l2 needs Linux");
#endif
    }
    case CameraBackend::kLibcamera: {
#ifdef PANONAV_HAVE_LIBCAMERA
      auto o = live_options<LibcameraOptions>(c);
      o.camera_id = c.device;
      return as_camera(LibcameraCamera::create(o));
#else
      return unsupported(
          "camera backend libcamera is not in this build (configure with "
          "-DPANONAV_WITH_LIBCAMERA=ON)");
#endif
    }
    case CameraBackend::kReplay: {
      replay::ImageFolderOptions o;
      o.folder = c.device;
      o.fps = c.fps;
      o.replay = replay_options(c);
      return as_camera(replay::ImageFolderCamera::open(o));
    }
    case CameraBackend::kRecording:
      return as_camera(replay::RecordingCamera::open(c.device, replay_options(c)));
  }
  return invalid_argument("camera backend " + std::to_string(static_cast<int>(c.backend)) +
                          " is not one of v4l2, libcamera, replay, recording");
}

}  // namespace panonav
