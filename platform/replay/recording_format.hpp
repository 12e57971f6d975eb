// SPDX-License-Identifier: Apache-2.0
// The raw recording format (docs/CAMERA.md has it byte by byte): a 64-byte header, then one
// fixed-size record per frame, a 24-byte record header and a payload of frame_bytes (an MJPEG
// frame padded to the largest size the camera reported). Every number is little-endian. This
// file only encodes and parses bytes, so the fuzzer (tests/fuzz/fuzz_recording.cpp) can drive
// it without files; errors name the source and the byte offset of what is wrong.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "panonav/camera.hpp"
#include "panonav/pixel_format.hpp"
#include "panonav/status.hpp"

namespace panonav::replay {

inline constexpr std::array<std::uint8_t, 8> kRecordingMagic = {'P', 'N',  'R',  'E',
                                                                'C', 0x0D, 0x0A, 0x1A};
inline constexpr std::uint32_t kRecordingVersion = 1;
inline constexpr std::size_t kRecordingHeaderBytes = 64;
inline constexpr std::size_t kFrameRecordHeaderBytes = 24;
inline constexpr std::array<std::uint8_t, 4> kFrameMagic = {'P', 'N', 'F', 'R'};
// The frame count a writer leaves until close() patches it.
inline constexpr std::uint64_t kUnfinishedFrameCount = ~std::uint64_t{0};
inline constexpr int kMaxRecordingSide = 16384;
inline constexpr std::uint64_t kMaxRecordingFrameBytes = std::uint64_t{1} << 30;

struct RecordingHeader {
  PixelFormat format = PixelFormat::kRgb24;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t row_stride = 0;   // 0 for MJPEG
  std::uint64_t frame_bytes = 0;  // payload bytes per record: the frame, or the MJPEG maximum
  std::uint64_t frame_count = 0;

  std::uint64_t record_bytes() const { return kFrameRecordHeaderBytes + frame_bytes; }
  std::uint64_t record_offset(std::uint64_t index) const {
    return kRecordingHeaderBytes + index * record_bytes();
  }
};

struct FrameRecord {
  std::uint32_t bytes_used = 0;
  std::int64_t timestamp_ns = 0;
  std::uint64_t sequence = 0;
};

// The header for recording what `format` describes (frame_count 0). InvalidArgument when the
// format cannot be recorded (size out of range, stride too small, no MJPEG maximum).
Result<RecordingHeader> recording_header_for(const CameraFormat& format);

void encode_recording_header(const RecordingHeader& header,
                             std::span<std::uint8_t, kRecordingHeaderBytes> out);

// Checks every field; `name` (a path) starts each error message.
Result<RecordingHeader> parse_recording_header(std::span<const std::uint8_t> bytes,
                                               const std::string& name);

// DataLoss unless a file of `file_bytes` holds exactly header.frame_count records, naming the
// offset of the first incomplete record or of the excess bytes.
Status check_recording_size(const RecordingHeader& header, std::uint64_t file_bytes,
                            const std::string& name);

void encode_frame_record(const FrameRecord& record,
                         std::span<std::uint8_t, kFrameRecordHeaderBytes> out);

// Parses the record header at file offset `offset` (used only in messages) from `bytes` (at
// least kFrameRecordHeaderBytes). No allocation unless it fails.
Result<FrameRecord> parse_frame_record(std::span<const std::uint8_t> bytes,
                                       const RecordingHeader& header, std::uint64_t offset,
                                       const std::string& name);

}  // namespace panonav::replay
