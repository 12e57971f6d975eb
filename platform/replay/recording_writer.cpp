// SPDX-License-Identifier: Apache-2.0
#include "replay/recording_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace panonav::replay {

RecordingWriter::RecordingWriter(std::string path, RecordingHeader header, int fd)
    : path_(std::move(path)), header_(header), fd_(fd) {}

RecordingWriter::~RecordingWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Result<std::unique_ptr<RecordingWriter>> RecordingWriter::create(const std::string& path,
                                                                 const CameraFormat& format) {
  auto header = recording_header_for(format);
  if (!header) return Status(header.status().code(), path + ": " + header.status().message());
  // Never over an existing file (a recording is often irreplaceable) nor through a symlink: the
  // file is new, or the recording is refused before a byte is written.
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY, 0644);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) return not_found(path + ": no such folder");
    if (err == EEXIST) {
      return invalid_argument(path +
                              ": exists (or is a symlink); refusing to overwrite it: "
                              "remove it or record to a new name");
    }
    return io_error(path + ": cannot create: " + std::strerror(err));
  }
  std::unique_ptr<RecordingWriter> w(new RecordingWriter(path, *header, fd));
  RecordingHeader unfinished = *header;
  unfinished.frame_count = kUnfinishedFrameCount;
  std::array<std::uint8_t, kRecordingHeaderBytes> bytes{};
  encode_recording_header(unfinished, bytes);
  PANONAV_RETURN_IF_ERROR(w->write_all(bytes.data(), bytes.size(), 0));
  w->header_.frame_count = 0;
  return w;
}

Status RecordingWriter::write_all(const std::uint8_t* data, std::size_t n, std::uint64_t offset) {
  while (n > 0) {
    const ssize_t r = ::pwrite(fd_, data, n, static_cast<off_t>(offset));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      return io_error(path_ + ": write at offset " + std::to_string(offset) + ": " +
                      std::strerror(r < 0 ? errno : EIO));
    }
    data += r;
    n -= static_cast<std::size_t>(r);
    offset += static_cast<std::uint64_t>(r);
  }
  return Status::ok();
}

Status RecordingWriter::write(const Frame& frame) {
  if (fd_ < 0) return failed_precondition(path_ + ": write() after close()");
  const RecordingHeader& h = header_;
  const bool mjpeg = h.format == PixelFormat::kMjpeg;
  if (frame.format != h.format || frame.width != static_cast<int>(h.width) ||
      frame.height != static_cast<int>(h.height) || (!mjpeg && frame.row_stride != h.row_stride)) {
    return invalid_argument(path_ + ": frame " + std::to_string(h.frame_count) + " is " +
                            pixel_format_name(frame.format) + " " + std::to_string(frame.width) +
                            "x" + std::to_string(frame.height) + " stride " +
                            std::to_string(frame.row_stride) + ", the recording " +
                            pixel_format_name(h.format) + " " + std::to_string(h.width) + "x" +
                            std::to_string(h.height) + " stride " + std::to_string(h.row_stride));
  }
  if (mjpeg ? (frame.bytes_used == 0 || frame.bytes_used > h.frame_bytes)
            : frame.bytes_used < h.frame_bytes) {
    return resource_exhausted(path_ + ": frame " + std::to_string(h.frame_count) + " has " +
                              std::to_string(frame.bytes_used) + " bytes; the recording takes " +
                              (mjpeg ? "1.." : "") + std::to_string(h.frame_bytes));
  }
  FrameRecord r;
  r.bytes_used = static_cast<std::uint32_t>(mjpeg ? frame.bytes_used : h.frame_bytes);
  r.timestamp_ns = frame.timestamp_ns;
  r.sequence = frame.sequence;
  std::array<std::uint8_t, kFrameRecordHeaderBytes> rec{};
  encode_frame_record(r, rec);
  const std::uint64_t offset = h.record_offset(h.frame_count);
  PANONAV_RETURN_IF_ERROR(write_all(rec.data(), rec.size(), offset));
  PANONAV_RETURN_IF_ERROR(write_all(frame.data, r.bytes_used, offset + rec.size()));
  // The MJPEG padding is never written: pwrite at the next record (or ftruncate at close)
  // leaves a hole, which reads as zeros and takes no disk space.
  ++header_.frame_count;
  return Status::ok();
}

Status RecordingWriter::close() {
  if (fd_ < 0) return Status::ok();
  const std::uint64_t end = header_.record_offset(header_.frame_count);
  Status s;
  if (::ftruncate(fd_, static_cast<off_t>(end)) != 0) {
    s = io_error(path_ + ": ftruncate to " + std::to_string(end) + ": " + std::strerror(errno));
  }
  if (s.is_ok()) {
    std::array<std::uint8_t, kRecordingHeaderBytes> bytes{};
    encode_recording_header(header_, bytes);
    s = write_all(bytes.data(), bytes.size(), 0);
  }
  if (s.is_ok() && ::fsync(fd_) != 0) {
    s = io_error(path_ + ": fsync: " + std::strerror(errno));
  }
  if (::close(fd_) != 0 && s.is_ok()) s = io_error(path_ + ": close: " + std::strerror(errno));
  fd_ = -1;
  return s;
}

}  // namespace panonav::replay
