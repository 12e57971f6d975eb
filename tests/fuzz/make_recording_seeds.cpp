// SPDX-License-Identifier: Apache-2.0
// Writes the recording fuzzer's seeds: `make_recording_seeds <dir>` fills <dir>/recording. The
// committed tests/fuzz/corpus/recording/ was made by this program. Seeds are small valid
// recordings of each kind and near misses (truncated, unfinished, a bad record marker).
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "replay/recording_format.hpp"

namespace {

using namespace panonav::replay;

std::vector<std::uint8_t> recording(const RecordingHeader& h, std::uint64_t frames,
                                    std::uint32_t bytes_used) {
  std::vector<std::uint8_t> out(kRecordingHeaderBytes);
  RecordingHeader with = h;
  with.frame_count = frames;
  encode_recording_header(with, std::span<std::uint8_t, kRecordingHeaderBytes>(out.data(), 64));
  for (std::uint64_t i = 0; i < frames; ++i) {
    std::array<std::uint8_t, kFrameRecordHeaderBytes> rec{};
    encode_frame_record({bytes_used, static_cast<std::int64_t>(1000 + 33 * i), i}, rec);
    out.insert(out.end(), rec.begin(), rec.end());
    for (std::uint64_t k = 0; k < h.frame_bytes; ++k) {
      out.push_back(k < bytes_used ? static_cast<std::uint8_t>(i + k) : 0);
    }
  }
  return out;
}

bool write(const std::filesystem::path& p, const std::vector<std::uint8_t>& b) {
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = b.empty() || std::fwrite(b.data(), 1, b.size(), f) == b.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus dir>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = std::filesystem::path(argv[1]) / "recording";
  std::filesystem::create_directories(dir);
  RecordingHeader yuyv;
  yuyv.format = panonav::PixelFormat::kYuyv;
  yuyv.width = 4;
  yuyv.height = 2;
  yuyv.row_stride = 8;
  yuyv.frame_bytes = 16;
  RecordingHeader nv12 = yuyv;
  nv12.format = panonav::PixelFormat::kNv12;
  nv12.width = 3;
  nv12.height = 3;
  nv12.row_stride = 4;
  nv12.frame_bytes = 4 * 3 + 4 * 2;
  RecordingHeader mjpeg = yuyv;
  mjpeg.format = panonav::PixelFormat::kMjpeg;
  mjpeg.row_stride = 0;
  mjpeg.frame_bytes = 12;
  bool ok = true;
  ok &= write(dir / "yuyv_3_frames.pnrec", recording(yuyv, 3, 16));
  ok &= write(dir / "nv12_1_frame.pnrec", recording(nv12, 1, 20));
  ok &= write(dir / "mjpeg_4_frames.pnrec", recording(mjpeg, 4, 7));
  ok &= write(dir / "empty.pnrec", recording(mjpeg, 0, 0));
  std::vector<std::uint8_t> cut = recording(yuyv, 2, 16);
  cut.resize(cut.size() - 5);
  ok &= write(dir / "truncated.pnrec", cut);
  std::vector<std::uint8_t> unfinished = recording(mjpeg, 2, 3);
  for (int i = 40; i < 48; ++i) unfinished[static_cast<std::size_t>(i)] = 0xFF;
  ok &= write(dir / "unfinished.pnrec", unfinished);
  std::vector<std::uint8_t> marker = recording(yuyv, 2, 16);
  marker[kRecordingHeaderBytes + yuyv.record_bytes()] = 'X';
  ok &= write(dir / "bad_marker.pnrec", marker);
  if (!ok) {
    std::fprintf(stderr, "make_recording_seeds: cannot write into %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
