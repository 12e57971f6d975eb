// SPDX-License-Identifier: Apache-2.0
// Camera that plays a raw recording back bit for bit: the same bytes, sizes, timestamps and
// sequence numbers as were captured (when looping, later passes shift timestamps and sequence
// numbers by whole passes so that both keep increasing). open() checks the header and the file
// size; next() reads one record with one pread into a buffer allocated by start(), so playback
// allocates nothing per frame. Corrupt records are errors naming their offset.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "panonav/camera.hpp"
#include "replay/recording_format.hpp"
#include "replay/replay_pacer.hpp"

namespace panonav::replay {

class RecordingCamera final : public Camera {
 public:
  static Result<std::unique_ptr<RecordingCamera>> open(const std::string& path,
                                                       ReplayOptions options = {});
  ~RecordingCamera() override;
  RecordingCamera(const RecordingCamera&) = delete;
  RecordingCamera& operator=(const RecordingCamera&) = delete;

  Status start() override;
  Status next(Frame* frame, std::chrono::milliseconds timeout) override;
  Status release(Frame* frame) override;
  void stop() override;
  CameraFormat format() const override;
  CameraStats stats() const override { return stats_; }

  const RecordingHeader& header() const { return header_; }

 private:
  RecordingCamera(std::string path, ReplayOptions options, RecordingHeader header, int fd);
  Status read_record(std::uint64_t index, FrameRecord* record, std::uint8_t* into);
  Status load_pending();

  std::string path_;
  ReplayOptions options_;
  RecordingHeader header_;
  int fd_ = -1;
  ReplayPacer pacer_;
  std::vector<std::uint8_t> buffer_;  // one record: header then payload
  bool started_ = false;
  bool held_ = false;
  bool pending_ = false;  // buffer_ holds frame `index_`, read but not yet due
  FrameRecord record_;
  std::uint64_t index_ = 0;
  std::uint64_t pass_ = 0;
  std::int64_t prev_timestamp_ns_ = 0;
  bool delivered_in_pass_ = false;  // prev_timestamp_ns_ is of this pass
  // Per pass: how far timestamps and sequence numbers move on.
  std::int64_t pass_ns_ = 0;
  std::uint64_t pass_sequence_ = 0;
  CameraStats stats_;
};

}  // namespace panonav::replay
