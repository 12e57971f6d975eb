// SPDX-License-Identifier: Apache-2.0
// Camera on libcamera (Raspberry Pi CSI cameras, ISP pipelines; UVC cameras too), built with
// PANONAV_WITH_LIBCAMERA. start() starts a camera manager, picks the camera, generates a
// configuration for the viewfinder (or raw) role, asks for the format and size and checks what
// validate() made of them, allocates a fixed set of frame buffers, maps them, and queues one
// request per buffer. Completed requests come in on libcamera's thread; the newest is handed to
// next() through one atomic slot (an older one still in the slot is requeued unseen and counted
// as dropped) and an eventfd that next() polls with its timeout, so no lock is shared with that
// thread. libcamera's headers stay inside the .cpp.
#pragma once

#include <memory>
#include <string>

#include "panonav/camera.hpp"
#include "panonav/status.hpp"

namespace panonav {

struct LibcameraOptions {
  std::string camera_id;  // empty: the first camera libcamera lists
  PixelFormat format = PixelFormat::kYuyv;
  int width = 640;
  int height = 480;
  int buffers = 4;                  // requests in flight, 2..16
  bool raw_role = false;            // StreamRole::Raw instead of Viewfinder
  bool accept_driver_size = false;  // take the size libcamera adjusts to instead of refusing
};

class LibcameraCamera final : public Camera {
 public:
  static constexpr int kMaxBuffers = 16;

  static Result<std::unique_ptr<LibcameraCamera>> create(LibcameraOptions options);
  ~LibcameraCamera() override;
  LibcameraCamera(const LibcameraCamera&) = delete;
  LibcameraCamera& operator=(const LibcameraCamera&) = delete;

  Status start() override;
  Status next(Frame* frame, std::chrono::milliseconds timeout) override;
  Status release(Frame* frame) override;
  void stop() override;
  CameraFormat format() const override;
  CameraStats stats() const override;

  // libcamera's version string, for messages and the docs' compatibility note.
  static std::string library_version();

 private:
  struct Impl;
  explicit LibcameraCamera(LibcameraOptions options);
  std::unique_ptr<Impl> impl_;
};

}  // namespace panonav
