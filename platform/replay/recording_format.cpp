// SPDX-License-Identifier: Apache-2.0
#include "replay/recording_format.hpp"

#include <algorithm>
#include <cstring>

namespace panonav::replay {
namespace {

// Header field offsets; docs/CAMERA.md lists the same table.
constexpr std::size_t kOffVersion = 8, kOffHeaderBytes = 12, kOffFormat = 16, kOffWidth = 20,
                      kOffHeight = 24, kOffStride = 28, kOffFrameBytes = 32, kOffCount = 40,
                      kOffReserved = 48;
// Record header field offsets.
constexpr std::size_t kRecOffBytesUsed = 4, kRecOffTimestamp = 8, kRecOffSequence = 16;

void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t get32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t get64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::string at(const std::string& name, std::uint64_t offset) {
  return name + ": offset " + std::to_string(offset) + ": ";
}

bool known_format(std::uint32_t v) {
  return v == static_cast<std::uint32_t>(PixelFormat::kRgb24) ||
         v == static_cast<std::uint32_t>(PixelFormat::kYuyv) ||
         v == static_cast<std::uint32_t>(PixelFormat::kNv12) ||
         v == static_cast<std::uint32_t>(PixelFormat::kMjpeg);
}

std::uint64_t min_stride(PixelFormat f, std::uint64_t width) {
  switch (f) {
    case PixelFormat::kRgb24:
      return 3 * width;
    case PixelFormat::kYuyv:
      return 2 * width;
    case PixelFormat::kNv12:
      return width;
    case PixelFormat::kMjpeg:
      return 0;
  }
  return 0;
}

}  // namespace

Result<RecordingHeader> recording_header_for(const CameraFormat& f) {
  if (f.width <= 0 || f.height <= 0 || f.width > kMaxRecordingSide ||
      f.height > kMaxRecordingSide) {
    return invalid_argument("recording: frame size " + std::to_string(f.width) + "x" +
                            std::to_string(f.height) + " outside 1.." +
                            std::to_string(kMaxRecordingSide));
  }
  RecordingHeader h;
  h.format = f.format;
  h.width = static_cast<std::uint32_t>(f.width);
  h.height = static_cast<std::uint32_t>(f.height);
  if (f.format == PixelFormat::kMjpeg) {
    if (f.max_frame_bytes == 0 || f.max_frame_bytes > kMaxRecordingFrameBytes) {
      return invalid_argument("recording: MJPEG needs a maximum frame size in 1.." +
                              std::to_string(kMaxRecordingFrameBytes) + " bytes, not " +
                              std::to_string(f.max_frame_bytes));
    }
    h.frame_bytes = f.max_frame_bytes;
    return h;
  }
  if (f.row_stride < min_stride(f.format, h.width) || f.row_stride > 0xFFFFFFFFu) {
    return invalid_argument("recording: row stride " + std::to_string(f.row_stride) +
                            " too small for " + pixel_format_name(f.format) + " width " +
                            std::to_string(f.width));
  }
  h.row_stride = static_cast<std::uint32_t>(f.row_stride);
  h.frame_bytes = pixel_format_frame_bytes(f.format, f.width, f.height, f.row_stride);
  if (h.frame_bytes == 0 || h.frame_bytes > kMaxRecordingFrameBytes) {
    return invalid_argument("recording: " + std::to_string(h.frame_bytes) + " bytes per frame");
  }
  return h;
}

void encode_recording_header(const RecordingHeader& h,
                             std::span<std::uint8_t, kRecordingHeaderBytes> out) {
  std::fill(out.begin(), out.end(), std::uint8_t{0});
  std::copy(kRecordingMagic.begin(), kRecordingMagic.end(), out.begin());
  std::uint8_t* p = out.data();
  put32(p + kOffVersion, kRecordingVersion);
  put32(p + kOffHeaderBytes, static_cast<std::uint32_t>(kRecordingHeaderBytes));
  put32(p + kOffFormat, static_cast<std::uint32_t>(h.format));
  put32(p + kOffWidth, h.width);
  put32(p + kOffHeight, h.height);
  put32(p + kOffStride, h.row_stride);
  put64(p + kOffFrameBytes, h.frame_bytes);
  put64(p + kOffCount, h.frame_count);
}

Result<RecordingHeader> parse_recording_header(std::span<const std::uint8_t> bytes,
                                               const std::string& name) {
  if (bytes.size() < kRecordingHeaderBytes) {
    return data_loss(name + ": truncated header: " + std::to_string(bytes.size()) + " of " +
                     std::to_string(kRecordingHeaderBytes) + " bytes");
  }
  const std::uint8_t* p = bytes.data();
  if (!std::equal(kRecordingMagic.begin(), kRecordingMagic.end(), p)) {
    return data_loss(at(name, 0) + "not a panonav recording (bad magic)");
  }
  const std::uint32_t version = get32(p + kOffVersion);
  if (version != kRecordingVersion) {
    return unsupported(at(name, kOffVersion) + "format version " + std::to_string(version) +
                       "; this build reads version " + std::to_string(kRecordingVersion));
  }
  const std::uint32_t header_bytes = get32(p + kOffHeaderBytes);
  if (header_bytes != kRecordingHeaderBytes) {
    return data_loss(at(name, kOffHeaderBytes) + "header size " + std::to_string(header_bytes) +
                     ", expected " + std::to_string(kRecordingHeaderBytes));
  }
  const std::uint32_t format = get32(p + kOffFormat);
  if (!known_format(format)) {
    return data_loss(at(name, kOffFormat) + "unknown pixel format " + std::to_string(format));
  }
  RecordingHeader h;
  h.format = static_cast<PixelFormat>(format);
  h.width = get32(p + kOffWidth);
  h.height = get32(p + kOffHeight);
  h.row_stride = get32(p + kOffStride);
  h.frame_bytes = get64(p + kOffFrameBytes);
  h.frame_count = get64(p + kOffCount);
  const auto side = static_cast<std::uint32_t>(kMaxRecordingSide);
  if (h.width == 0 || h.width > side) {
    return data_loss(at(name, kOffWidth) + "width " + std::to_string(h.width) + " outside 1.." +
                     std::to_string(side));
  }
  if (h.height == 0 || h.height > side) {
    return data_loss(at(name, kOffHeight) + "height " + std::to_string(h.height) + " outside 1.." +
                     std::to_string(side));
  }
  if (h.format == PixelFormat::kMjpeg) {
    if (h.row_stride != 0) {
      return data_loss(at(name, kOffStride) + "row stride " + std::to_string(h.row_stride) +
                       " for MJPEG, which has none (0)");
    }
    if (h.frame_bytes == 0 || h.frame_bytes > kMaxRecordingFrameBytes) {
      return data_loss(at(name, kOffFrameBytes) + "maximum frame size " +
                       std::to_string(h.frame_bytes) + " outside 1.." +
                       std::to_string(kMaxRecordingFrameBytes));
    }
  } else {
    const std::uint64_t min = min_stride(h.format, h.width);
    if (h.row_stride < min || h.row_stride > 16 * min) {
      return data_loss(at(name, kOffStride) + "row stride " + std::to_string(h.row_stride) +
                       " outside " + std::to_string(min) + ".." + std::to_string(16 * min) +
                       " for " + pixel_format_name(h.format) + " width " + std::to_string(h.width));
    }
    const std::size_t want = pixel_format_frame_bytes(h.format, static_cast<int>(h.width),
                                                      static_cast<int>(h.height), h.row_stride);
    if (h.frame_bytes != want) {
      return data_loss(at(name, kOffFrameBytes) + "frame size " + std::to_string(h.frame_bytes) +
                       ", but " + pixel_format_name(h.format) + " " + std::to_string(h.width) +
                       "x" + std::to_string(h.height) + " with stride " +
                       std::to_string(h.row_stride) + " is " + std::to_string(want));
    }
    if (h.frame_bytes > kMaxRecordingFrameBytes) {
      return data_loss(at(name, kOffFrameBytes) + "frame size " + std::to_string(h.frame_bytes) +
                       " above " + std::to_string(kMaxRecordingFrameBytes));
    }
  }
  for (std::size_t i = kOffReserved; i < kRecordingHeaderBytes; ++i) {
    if (p[i] != 0) return data_loss(at(name, i) + "reserved byte is not zero");
  }
  return h;
}

Status check_recording_size(const RecordingHeader& h, std::uint64_t file_bytes,
                            const std::string& name) {
  const std::uint64_t record = h.record_bytes();
  const std::uint64_t complete =
      file_bytes < kRecordingHeaderBytes ? 0 : (file_bytes - kRecordingHeaderBytes) / record;
  if (h.frame_count == kUnfinishedFrameCount) {
    return data_loss(at(name, kOffCount) + "frame count never written (the recorder did not " +
                     "close the file); " + std::to_string(complete) + " complete frames follow");
  }
  if (h.frame_count > (~std::uint64_t{0} - kRecordingHeaderBytes) / record) {
    return data_loss(at(name, kOffCount) + "frame count " + std::to_string(h.frame_count) +
                     " is impossibly large");
  }
  const std::uint64_t expected = h.record_offset(h.frame_count);
  if (file_bytes < expected) {
    return data_loss(at(name, h.record_offset(complete)) + "truncated: frame " +
                     std::to_string(complete) + " of " + std::to_string(h.frame_count) +
                     " is incomplete (" + std::to_string(file_bytes) + " bytes, " +
                     std::to_string(expected) + " expected)");
  }
  if (file_bytes > expected) {
    return data_loss(at(name, expected) + std::to_string(file_bytes - expected) +
                     " bytes after the last of " + std::to_string(h.frame_count) + " frames");
  }
  return Status::ok();
}

void encode_frame_record(const FrameRecord& r,
                         std::span<std::uint8_t, kFrameRecordHeaderBytes> out) {
  std::copy(kFrameMagic.begin(), kFrameMagic.end(), out.begin());
  put32(out.data() + kRecOffBytesUsed, r.bytes_used);
  put64(out.data() + kRecOffTimestamp, static_cast<std::uint64_t>(r.timestamp_ns));
  put64(out.data() + kRecOffSequence, r.sequence);
}

Result<FrameRecord> parse_frame_record(std::span<const std::uint8_t> bytes,
                                       const RecordingHeader& h, std::uint64_t offset,
                                       const std::string& name) {
  if (bytes.size() < kFrameRecordHeaderBytes) {
    return data_loss(at(name, offset) + "truncated frame record");
  }
  const std::uint8_t* p = bytes.data();
  if (!std::equal(kFrameMagic.begin(), kFrameMagic.end(), p)) {
    return data_loss(at(name, offset) + "no frame record marker 'PNFR' (corrupt or misaligned)");
  }
  FrameRecord r;
  r.bytes_used = get32(p + kRecOffBytesUsed);
  r.timestamp_ns = static_cast<std::int64_t>(get64(p + kRecOffTimestamp));
  r.sequence = get64(p + kRecOffSequence);
  const bool mjpeg = h.format == PixelFormat::kMjpeg;
  if (mjpeg ? (r.bytes_used == 0 || r.bytes_used > h.frame_bytes) : r.bytes_used != h.frame_bytes) {
    return data_loss(at(name, offset + kRecOffBytesUsed) + std::to_string(r.bytes_used) +
                     " bytes used; the header allows " + (mjpeg ? "1.." : std::string()) +
                     std::to_string(h.frame_bytes));
  }
  if (r.timestamp_ns < 0) {
    return data_loss(at(name, offset + kRecOffTimestamp) + "negative timestamp");
  }
  return r;
}

}  // namespace panonav::replay
