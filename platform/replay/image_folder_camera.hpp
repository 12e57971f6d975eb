// SPDX-License-Identifier: Apache-2.0
// Camera that replays a folder of equirectangular PNG or JPEG frames, in the byte order of their
// file names, as RGB24 frames. Capture times come from an optional timestamps file
// (timestamps_file.hpp: one per frame) or are spaced 1/fps apart from 0. In a scenegen folder
// (any *_rgb.png present) only the *_rgb.png images are frames, not the ground truth beside them.
// Every frame must have the size of the first that decodes; a frame that cannot be read or has
// another size is skipped: next() returns an error naming the file and why, counts it in
// stats().errors, and the next call delivers the frame after it. This backend decodes each frame
// when next() is called, which allocates: it is for offline replay and tests; use a raw recording
// (recording_camera.hpp) where the per-frame path must not allocate.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "panonav/camera.hpp"
#include "replay/replay_pacer.hpp"
#include "vision/image.hpp"

namespace panonav::replay {

struct ImageFolderOptions {
  std::string folder;
  std::string timestamps;  // path of the timestamps file; empty: 1/fps apart from 0
  double fps = 30.0;       // used without a timestamps file
  ReplayOptions replay;
};

class ImageFolderCamera final : public Camera {
 public:
  // Lists and checks the folder, reads the timestamps and decodes the first frame for the size.
  static Result<std::unique_ptr<ImageFolderCamera>> open(ImageFolderOptions options);

  Status start() override;
  Status next(Frame* frame, std::chrono::milliseconds timeout) override;
  Status release(Frame* frame) override;
  void stop() override;
  CameraFormat format() const override { return format_; }
  CameraStats stats() const override { return stats_; }

  // The frames' paths in replay order.
  const std::vector<std::string>& files() const { return files_; }

 private:
  explicit ImageFolderCamera(ImageFolderOptions options);

  ImageFolderOptions options_;
  std::vector<std::string> files_;
  std::vector<std::int64_t> timestamps_;
  std::int64_t pass_ns_ = 0;
  ReplayPacer pacer_;
  vision::RgbImage image_;
  CameraFormat format_;
  CameraStats stats_;
  bool started_ = false;
  bool held_ = false;
  std::size_t index_ = 0;
  std::size_t first_good_ = 0;  // the frame that set the stream's format
  std::uint64_t pass_ = 0;
};

}  // namespace panonav::replay
