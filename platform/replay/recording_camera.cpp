// SPDX-License-Identifier: Apache-2.0
#include "replay/recording_camera.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace panonav::replay {
namespace {

// The pass length of a one-frame recording that loops (there is no interval to measure).
constexpr std::int64_t kSingleFramePeriodNs = 33333333;

Status pread_all(int fd, std::uint8_t* into, std::size_t n, std::uint64_t offset,
                 const std::string& path) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(fd, into + done, n - done, static_cast<off_t>(offset + done));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      return io_error(path + ": read at offset " + std::to_string(offset + done) + ": " +
                      std::strerror(errno));
    }
    if (r == 0) {
      return data_loss(path + ": offset " + std::to_string(offset + done) +
                       ": file ends inside a frame record (it shrank while open?)");
    }
    done += static_cast<std::size_t>(r);
  }
  return Status::ok();
}

}  // namespace

RecordingCamera::RecordingCamera(std::string path, ReplayOptions options, RecordingHeader header,
                                 int fd)
    : path_(std::move(path)), options_(options), header_(header), fd_(fd), pacer_(options.pacing) {}

RecordingCamera::~RecordingCamera() {
  if (fd_ >= 0) ::close(fd_);
}

Result<std::unique_ptr<RecordingCamera>> RecordingCamera::open(const std::string& path,
                                                               ReplayOptions options) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) return not_found(path + ": no such file");
    return io_error(path + ": cannot open: " + std::strerror(err));
  }
  std::unique_ptr<RecordingCamera> cam(new RecordingCamera(path, options, {}, fd));
  struct stat st {};
  if (::fstat(fd, &st) != 0) return io_error(path + ": fstat: " + std::strerror(errno));
  std::array<std::uint8_t, kRecordingHeaderBytes> head{};
  const std::size_t have = st.st_size < static_cast<off_t>(head.size())
                               ? static_cast<std::size_t>(st.st_size)
                               : head.size();
  PANONAV_RETURN_IF_ERROR(pread_all(fd, head.data(), have, 0, path));
  PANONAV_ASSIGN_OR_RETURN(cam->header_,
                           parse_recording_header(std::span(head.data(), have), path));
  const auto file_bytes = static_cast<std::uint64_t>(st.st_size);
  if (cam->header_.frame_count == kUnfinishedFrameCount && options.accept_unfinished) {
    // What the writer got to disk before it died: every complete record (a partial last one,
    // or an MJPEG frame whose padding was never reached, is left out).
    cam->header_.frame_count = (file_bytes - kRecordingHeaderBytes) / cam->header_.record_bytes();
  } else {
    PANONAV_RETURN_IF_ERROR(check_recording_size(cam->header_, file_bytes, path));
  }
  const std::uint64_t n = cam->header_.frame_count;
  if (n > 0) {
    // The first and last readable records give how far time and sequence numbers move per
    // loop pass; damaged records are skipped here as next() skips them.
    std::array<std::uint8_t, kFrameRecordHeaderBytes> rec{};
    auto read_header = [&](std::uint64_t index, FrameRecord* out) -> Status {
      const std::uint64_t offset = cam->header_.record_offset(index);
      PANONAV_RETURN_IF_ERROR(pread_all(fd, rec.data(), rec.size(), offset, path));
      PANONAV_ASSIGN_OR_RETURN(*out, parse_frame_record(rec, cam->header_, offset, path));
      return Status::ok();
    };
    FrameRecord first, last;
    std::uint64_t lo = 0;
    Status first_error = read_header(0, &first);
    while (!first_error.is_ok() && ++lo < n) {
      if (read_header(lo, &first).is_ok()) break;
    }
    if (lo == n) {
      return data_loss(path + ": none of its " + std::to_string(n) +
                       " frame records can be read; the first: " + first_error.message());
    }
    std::uint64_t hi = n - 1;
    while (hi > lo && !read_header(hi, &last).is_ok()) --hi;
    if (hi == lo) last = first;
    if (last.timestamp_ns < first.timestamp_ns) {
      return data_loss(path + ": offset " + std::to_string(cam->header_.record_offset(hi) + 8) +
                       ": the last timestamp is before the first");
    }
    const std::int64_t span = last.timestamp_ns - first.timestamp_ns;
    const std::uint64_t frames = hi - lo + 1;
    cam->pass_ns_ =
        frames > 1 ? span + span / static_cast<std::int64_t>(frames - 1) : kSingleFramePeriodNs;
    cam->pass_sequence_ = last.sequence - first.sequence + 1;
  }
  return cam;
}

CameraFormat RecordingCamera::format() const {
  CameraFormat f;
  f.format = header_.format;
  f.width = static_cast<int>(header_.width);
  f.height = static_cast<int>(header_.height);
  f.row_stride = header_.row_stride;
  f.max_frame_bytes = header_.frame_bytes;
  return f;
}

Status RecordingCamera::start() {
  if (started_) return failed_precondition(path_ + ": start() while already started");
  buffer_.assign(header_.record_bytes(), 0);
  index_ = 0;
  pass_ = 0;
  held_ = false;
  pending_ = false;
  delivered_in_pass_ = false;
  pacer_.restart();
  started_ = true;
  return Status::ok();
}

void RecordingCamera::stop() {
  started_ = false;
  held_ = false;
  pending_ = false;
}

Status RecordingCamera::read_record(std::uint64_t index, FrameRecord* record, std::uint8_t* into) {
  const std::uint64_t offset = header_.record_offset(index);
  PANONAV_RETURN_IF_ERROR(pread_all(fd_, into, header_.record_bytes(), offset, path_));
  PANONAV_ASSIGN_OR_RETURN(*record, parse_frame_record(std::span(into, kFrameRecordHeaderBytes),
                                                       header_, offset, path_));
  return Status::ok();
}

Status RecordingCamera::load_pending() {
  if (index_ == header_.frame_count) {
    if (!options_.loop || header_.frame_count == 0) {
      return {kCameraEndOfStream, path_ + ": end of recording after " +
                                      std::to_string(header_.frame_count) + " frames"};
    }
    index_ = 0;
    ++pass_;
    delivered_in_pass_ = false;
  }
  Status s = read_record(index_, &record_, buffer_.data());
  if (s.is_ok() && delivered_in_pass_ && record_.timestamp_ns < prev_timestamp_ns_) {
    s = data_loss(path_ + ": offset " + std::to_string(header_.record_offset(index_) + 8) +
                  ": frame " + std::to_string(index_) + "'s timestamp is before the previous");
  }
  if (!s.is_ok()) {
    // The record is skipped (records have a fixed size, so the next one is where it always
    // is): the error names it once, and the next call reads the record after it.
    ++stats_.errors;
    ++index_;
    return Status(s.code(), s.message() + " (frame skipped)");
  }
  pending_ = true;
  return Status::ok();
}

Status RecordingCamera::next(Frame* frame, std::chrono::milliseconds timeout) {
  if (!started_) return failed_precondition(path_ + ": next() before start()");
  if (held_) return failed_precondition(path_ + ": next() while holding a frame; release it");
  if (!pending_) PANONAV_RETURN_IF_ERROR(load_pending());
  const std::int64_t shift = static_cast<std::int64_t>(pass_) * pass_ns_;
  if (!pacer_.wait(record_.timestamp_ns + shift, timeout)) {
    ++stats_.timeouts;
    return {kCameraTimeout, path_ + ": frame " + std::to_string(index_) + " is not due within " +
                                std::to_string(timeout.count()) + " ms"};
  }
  pending_ = false;
  held_ = true;
  prev_timestamp_ns_ = record_.timestamp_ns;
  delivered_in_pass_ = true;
  ++stats_.frames;
  frame->data = buffer_.data() + kFrameRecordHeaderBytes;
  frame->bytes_used = record_.bytes_used;
  frame->format = header_.format;
  frame->width = static_cast<int>(header_.width);
  frame->height = static_cast<int>(header_.height);
  frame->row_stride = header_.row_stride;
  frame->timestamp_ns = record_.timestamp_ns + shift;
  frame->sequence = record_.sequence + pass_ * pass_sequence_;
  frame->slot = 0;
  ++index_;
  return Status::ok();
}

Status RecordingCamera::release(Frame* frame) {
  if (!held_ || frame == nullptr || frame->slot != 0) {
    return failed_precondition(path_ + ": release() of a frame that is not held");
  }
  held_ = false;
  *frame = Frame{};
  return Status::ok();
}

}  // namespace panonav::replay
