// SPDX-License-Identifier: Apache-2.0
#include "app/daemon_backends.hpp"

#include "can/can_log_bus.hpp"
#include "can/socketcan_bus.hpp"
#include "linux/v4l2_camera.hpp"
#include "replay/image_folder_camera.hpp"
#include "replay/recording_camera.hpp"
#ifdef PANONAV_HAVE_LIBCAMERA
#include "linux/libcamera_camera.hpp"
#endif

namespace panonav::app {
namespace {

template <typename T>
Result<std::unique_ptr<Camera>> as_camera(Result<std::unique_ptr<T>> r) {
  if (!r) return r.status();
  return std::unique_ptr<Camera>(std::move(*r));
}

replay::ReplayOptions replay_options(const CameraConfig& c) {
  replay::ReplayOptions o;
  o.pacing = c.realtime_pacing ? replay::ReplayPacing::kRealTime : replay::ReplayPacing::kFastest;
  o.loop = c.loop;
  return o;
}

}  // namespace

std::string can_destination(const CanConfig& c) {
  const std::string fd = c.fd ? " (CAN FD)" : "";
  if (c.backend == CanBackend::kLog) {
    return "log " + c.log_path + " (as " + c.interface + (c.fd ? ", CAN FD" : "") + ")";
  }
  return c.interface + fd;
}

bool camera_clock_is_monotonic(CameraBackend backend) {
  return backend == CameraBackend::kV4l2 || backend == CameraBackend::kLibcamera;
}

Result<std::unique_ptr<Camera>> open_camera(const CameraConfig& c) {
  switch (c.backend) {
    case CameraBackend::kV4l2: {
      V4l2CameraOptions o;
      o.device = c.device;
      o.format = c.format;
      o.width = c.width;
      o.height = c.height;
      o.buffers = c.buffers;
      return as_camera(V4l2Camera::create(o));
    }
    case CameraBackend::kLibcamera: {
#ifdef PANONAV_HAVE_LIBCAMERA
      LibcameraOptions o;
      o.camera_id = c.device;
      o.format = c.format;
      o.width = c.width;
      o.height = c.height;
      o.buffers = c.buffers;
      return as_camera(LibcameraCamera::create(o));
#else
      return unsupported(
          "camera.backend: libcamera is not in this build (configure with "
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
  return invalid_argument("camera.backend: unknown backend");
}

Result<OpenedBus> open_can_bus(const CanConfig& c) {
  OpenedBus out;
  if (c.backend == CanBackend::kLog) {
    PANONAV_ASSIGN_OR_RETURN(CanLogBus log, CanLogBus::create_writer(c.log_path, c.interface));
    auto bus = std::make_unique<CanLogBus>(std::move(log));
    CanLogBus* raw = bus.get();
    out.flush = [raw] { return raw->flush(); };
    out.bus = std::move(bus);
    return out;
  }
  SocketCanOptions o;
  o.interface = c.interface;
  o.fd = c.fd;
  o.queue_frames = static_cast<size_t>(c.queue_frames);
  PANONAV_ASSIGN_OR_RETURN(std::unique_ptr<SocketCanBus> bus, SocketCanBus::open(o));
  SocketCanBus* raw = bus.get();
  out.flush = [raw] { return raw->flush(); };
  out.bus = std::move(bus);
  return out;
}

}  // namespace panonav::app
