// SPDX-License-Identifier: Apache-2.0
// Writes camera frames to a raw recording (recording_format.hpp, docs/CAMERA.md). create()
// writes the header with the frame count marked unfinished; write() appends one fixed-size
// record per frame without allocating; close() patches the count. A recorder that dies before
// close() leaves a file the reader refuses with a message saying so. create() never replaces
// an existing file nor writes through a symlink (InvalidArgument naming the path).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "panonav/camera.hpp"
#include "panonav/status.hpp"
#include "replay/recording_format.hpp"

namespace panonav::replay {

class RecordingWriter {
 public:
  // Creates or replaces `path` for frames of `format`. Errors name the path.
  static Result<std::unique_ptr<RecordingWriter>> create(const std::string& path,
                                                         const CameraFormat& format);
  ~RecordingWriter();  // closes the file; without close() the count stays unfinished
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Appends `frame`, which must have the recording's format, size and stride (MJPEG: at most
  // header().frame_bytes). Raw formats store exactly frame_bytes from frame.data.
  Status write(const Frame& frame);
  // Patches the frame count, flushes and closes. Idempotent after success.
  Status close();

  const RecordingHeader& header() const { return header_; }
  std::uint64_t frames_written() const { return header_.frame_count; }

 private:
  RecordingWriter(std::string path, RecordingHeader header, int fd);
  Status write_all(const std::uint8_t* data, std::size_t n, std::uint64_t offset);

  std::string path_;
  RecordingHeader header_;
  int fd_ = -1;
};

}  // namespace panonav::replay
