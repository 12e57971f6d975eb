// SPDX-License-Identifier: Apache-2.0
// Raw recordings: the header bytes as documented, bit-exact playback of raw and MJPEG frames,
// every corruption reported with its offset, looping, real-time pacing, and no allocation per
// frame when writing or playing back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/alloc_counter.hpp"
#include "replay/recording_camera.hpp"
#include "replay/recording_format.hpp"
#include "replay/recording_writer.hpp"

namespace panonav::replay {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// One folder per test: ctest runs the tests of this binary in parallel.
fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() /
               ("panonav_rec_" + std::to_string(::getpid()) + "_" + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::uint8_t> file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_file_bytes(const fs::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

struct Captured {
  std::vector<std::uint8_t> bytes;
  std::int64_t timestamp_ns;
  std::uint64_t sequence;
};

CameraFormat yuyv_padded() {
  CameraFormat f;
  f.format = PixelFormat::kYuyv;
  f.width = 6;
  f.height = 3;
  f.row_stride = 16;  // 12 bytes of pixels, 4 of padding
  f.max_frame_bytes = 48;
  return f;
}

std::vector<Captured> random_frames(int n, std::size_t bytes, bool vary, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Captured> out;
  std::int64_t t = 123456789;
  std::uint64_t seq = 40;
  for (int i = 0; i < n; ++i) {
    const std::size_t size = vary ? 1 + rng() % bytes : bytes;
    Captured c{std::vector<std::uint8_t>(size), t, seq};
    for (auto& b : c.bytes) b = static_cast<std::uint8_t>(rng());
    out.push_back(std::move(c));
    t += 30000000 + static_cast<std::int64_t>(rng() % 5000000);  // irregular intervals
    seq += 1 + rng() % 2;                                        // with gaps (driver drops)
  }
  return out;
}

void record(const fs::path& path, const CameraFormat& f, const std::vector<Captured>& frames,
            bool close = true) {
  auto w = RecordingWriter::create(path.string(), f);
  ASSERT_TRUE(w.is_ok()) << w.status().to_string();
  for (const Captured& c : frames) {
    Frame fr;
    fr.data = c.bytes.data();
    fr.bytes_used = c.bytes.size();
    fr.format = f.format;
    fr.width = f.width;
    fr.height = f.height;
    fr.row_stride = f.row_stride;
    fr.timestamp_ns = c.timestamp_ns;
    fr.sequence = c.sequence;
    ASSERT_TRUE((*w)->write(fr).is_ok());
  }
  if (close) {
    ASSERT_TRUE((*w)->close().is_ok());
  }
}

std::unique_ptr<RecordingCamera> open_fastest(const fs::path& p, bool loop = false) {
  auto c = RecordingCamera::open(p.string(), {ReplayPacing::kFastest, loop});
  EXPECT_TRUE(c.is_ok()) << c.status().to_string();
  return c.is_ok() ? std::move(c).value() : nullptr;
}

TEST(Recording, HeaderBytesAreAsDocumented) {
  RecordingHeader h;
  h.format = PixelFormat::kNv12;
  h.width = 0x0780;  // 1920
  h.height = 0x03C0;
  h.row_stride = 0x0780;
  h.frame_bytes = 0x2A3000;  // 1920 * 960 * 3 / 2
  h.frame_count = 0x0102;
  std::array<std::uint8_t, kRecordingHeaderBytes> b{};
  encode_recording_header(h, b);
  const std::array<std::uint8_t, 64> want = {
      'P',  'N',  'R',  'E', 'C',  0x0D, 0x0A, 0x1A,  // magic
      1,    0,    0,    0,   64,   0,    0,    0,     // version, header bytes
      3,    0,    0,    0,   0x80, 0x07, 0,    0,     // format (NV12), width
      0xC0, 0x03, 0,    0,   0x80, 0x07, 0,    0,     // height, row stride
      0x00, 0x30, 0x2A, 0,   0,    0,    0,    0,     // frame bytes
      0x02, 0x01, 0,    0,   0,    0,    0,    0,     // frame count
  };                                                  // 48..63 reserved, zero
  EXPECT_EQ(b, want);
  auto back = parse_recording_header(b, "x");
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  EXPECT_EQ(back->frame_count, 0x0102u);
  EXPECT_EQ(back->record_offset(2), 64u + 2 * (24 + 0x2A3000u));

  std::array<std::uint8_t, kFrameRecordHeaderBytes> r{};
  encode_frame_record({0x01020304, 0x1122334455667788, 9}, r);
  const std::array<std::uint8_t, 24> rwant = {'P',  'N',  'F',  'R',  4,    3,    2,    1,
                                              0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11,
                                              9,    0,    0,    0,    0,    0,    0,    0};
  EXPECT_EQ(r, rwant);
}

TEST(Recording, RawFramesPlayBackBitExact) {
  const fs::path p = temp_dir() / "yuyv.pnrec";
  const CameraFormat f = yuyv_padded();
  const auto frames = random_frames(25, 48, false, 7);
  record(p, f, frames);
  EXPECT_EQ(fs::file_size(p), 64u + 25u * (24u + 48u));
  auto cam = open_fastest(p);
  ASSERT_NE(cam, nullptr);
  EXPECT_EQ(cam->header().frame_count, 25u);
  const CameraFormat g = cam->format();
  EXPECT_EQ(g.format, PixelFormat::kYuyv);
  EXPECT_EQ(g.width, 6);
  EXPECT_EQ(g.row_stride, 16u);
  ASSERT_TRUE(cam->start().is_ok());
  for (const Captured& c : frames) {
    Frame fr;
    ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
    ASSERT_EQ(fr.bytes_used, c.bytes.size());
    EXPECT_EQ(std::vector<std::uint8_t>(fr.data, fr.data + fr.bytes_used), c.bytes);
    EXPECT_EQ(fr.timestamp_ns, c.timestamp_ns);
    EXPECT_EQ(fr.sequence, c.sequence);
    EXPECT_EQ(fr.width, 6);
    EXPECT_EQ(fr.height, 3);
    EXPECT_EQ(fr.row_stride, 16u);
    ASSERT_TRUE(cam->release(&fr).is_ok());
  }
  Frame fr;
  const Status end = cam->next(&fr, milliseconds(0));
  EXPECT_TRUE(is_camera_end_of_stream(end)) << end.to_string();
  EXPECT_TRUE(contains(end.message(), "after 25 frames")) << end.message();
  EXPECT_EQ(cam->stats().frames, 25u);
}

TEST(Recording, MjpegFramesKeepTheirSizesAndArePaddedWithZeros) {
  const fs::path p = temp_dir() / "mjpeg.pnrec";
  CameraFormat f;
  f.format = PixelFormat::kMjpeg;
  f.width = 1920;
  f.height = 1080;
  f.max_frame_bytes = 8000;
  const auto frames = random_frames(12, 8000, true, 11);
  record(p, f, frames);
  const std::vector<std::uint8_t> raw = file_bytes(p);
  ASSERT_EQ(raw.size(), 64u + 12u * (24u + 8000u));
  // Frame 3's padding, after its bytes_used, reads as zeros.
  const std::size_t off = 64 + 3 * (24 + 8000) + 24;
  for (std::size_t i = frames[3].bytes.size(); i < 8000; ++i) ASSERT_EQ(raw[off + i], 0) << i;
  auto cam = open_fastest(p);
  ASSERT_TRUE(cam->start().is_ok());
  EXPECT_EQ(cam->format().max_frame_bytes, 8000u);
  EXPECT_EQ(cam->format().row_stride, 0u);
  for (const Captured& c : frames) {
    Frame fr;
    ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
    EXPECT_EQ(fr.format, PixelFormat::kMjpeg);
    EXPECT_EQ(std::vector<std::uint8_t>(fr.data, fr.data + fr.bytes_used), c.bytes);
    EXPECT_EQ(fr.timestamp_ns, c.timestamp_ns);
    ASSERT_TRUE(cam->release(&fr).is_ok());
  }
}

TEST(Recording, AnUnclosedRecordingIsRefusedSayingSo) {
  const fs::path p = temp_dir() / "crashed.pnrec";
  record(p, yuyv_padded(), random_frames(2, 48, false, 1), false);
  const auto r = RecordingCamera::open(p.string());
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_TRUE(contains(r.status().message(), p.string() + ": offset 40: frame count never"))
      << r.status().message();
  EXPECT_TRUE(contains(r.status().message(), "2 complete frames")) << r.status().message();

  // Asked to, the reader plays the complete frames, also when the last record is cut short.
  const auto frames = random_frames(3, 48, false, 1);
  fs::remove(p);  // the writer never overwrites
  record(p, yuyv_padded(), frames, false);
  std::vector<std::uint8_t> b = file_bytes(p);
  b.resize(b.size() - 30);
  put_file_bytes(p, b);
  auto cam = RecordingCamera::open(p.string(), {ReplayPacing::kFastest, false, true});
  ASSERT_TRUE(cam.is_ok()) << cam.status().to_string();
  EXPECT_EQ((*cam)->header().frame_count, 2u);
  ASSERT_TRUE((*cam)->start().is_ok());
  for (int i = 0; i < 2; ++i) {
    Frame fr;
    ASSERT_TRUE((*cam)->next(&fr, milliseconds(0)).is_ok());
    EXPECT_EQ(std::vector<std::uint8_t>(fr.data, fr.data + fr.bytes_used),
              frames[static_cast<std::size_t>(i)].bytes);
    ASSERT_TRUE((*cam)->release(&fr).is_ok());
  }
  Frame fr;
  EXPECT_TRUE(is_camera_end_of_stream((*cam)->next(&fr, milliseconds(0))));
}

TEST(Recording, TruncationAndExtraBytesNameTheOffset) {
  const fs::path p = temp_dir() / "cut.pnrec";
  record(p, yuyv_padded(), random_frames(3, 48, false, 2));
  std::vector<std::uint8_t> b = file_bytes(p);
  b.resize(b.size() - 10);
  put_file_bytes(p, b);
  auto r = RecordingCamera::open(p.string());
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_TRUE(contains(r.status().message(), "offset " + std::to_string(64 + 2 * 72) +
                                                 ": truncated: frame 2 of 3 is incomplete"))
      << r.status().message();

  b.resize(64 + 3 * 72 + 5, 0);
  put_file_bytes(p, b);
  r = RecordingCamera::open(p.string());
  EXPECT_TRUE(contains(r.status().message(), "offset 280: 5 bytes after the last of 3 frames"))
      << r.status().message();

  b.resize(20);
  put_file_bytes(p, b);
  r = RecordingCamera::open(p.string());
  EXPECT_TRUE(contains(r.status().message(), "truncated header: 20 of 64 bytes"))
      << r.status().message();
}

TEST(Recording, CorruptRecordsAreErrorsNamingTheOffset) {
  const fs::path p = temp_dir() / "corrupt.pnrec";
  CameraFormat f;
  f.format = PixelFormat::kMjpeg;
  f.width = 64;
  f.height = 32;
  f.max_frame_bytes = 100;
  record(p, f, random_frames(4, 100, true, 3));
  std::vector<std::uint8_t> b = file_bytes(p);
  const std::size_t rec1 = 64 + 1 * 124, rec2 = 64 + 2 * 124;
  b[rec1] = 'X';      // frame 1's marker
  b[rec2 + 4] = 101;  // frame 2 claims more than the 100 bytes a record holds
  b[rec2 + 5] = 0;
  put_file_bytes(p, b);
  auto cam = open_fastest(p);
  ASSERT_NE(cam, nullptr);
  ASSERT_TRUE(cam->start().is_ok());
  Frame fr;
  ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
  ASSERT_TRUE(cam->release(&fr).is_ok());
  Status s = cam->next(&fr, milliseconds(0));
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_TRUE(contains(s.message(), "offset " + std::to_string(rec1) + ": no frame record marker"))
      << s.message();
  EXPECT_EQ(cam->stats().errors, 1u);
  // Each damaged record is skipped once; the good ones after it still play, then the end.
  s = cam->next(&fr, milliseconds(0));
  EXPECT_TRUE(contains(s.message(), "offset " + std::to_string(rec2 + 4))) << s.message();
  ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
  EXPECT_EQ(fr.sequence, random_frames(4, 100, true, 3)[3].sequence);
  ASSERT_TRUE(cam->release(&fr).is_ok());
  EXPECT_TRUE(is_camera_end_of_stream(cam->next(&fr, milliseconds(0))));
  EXPECT_EQ(cam->stats().errors, 2u);
  EXPECT_EQ(cam->stats().frames, 2u);

  auto again = open_fastest(p);
  ASSERT_TRUE(again->start().is_ok());
  b[rec1] = 'P';
  put_file_bytes(p, b);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(again->next(&fr, milliseconds(0)).is_ok());
    ASSERT_TRUE(again->release(&fr).is_ok());
  }
  s = again->next(&fr, milliseconds(0));
  EXPECT_TRUE(contains(s.message(), "offset " + std::to_string(rec2 + 4) +
                                        ": 101 bytes used; the header allows 1..100"))
      << s.message();
}

TEST(Recording, TimestampsMustNotGoBack) {
  const fs::path p = temp_dir() / "back.pnrec";
  auto frames = random_frames(3, 48, false, 4);
  frames[1].timestamp_ns = frames[0].timestamp_ns - 1;
  record(p, yuyv_padded(), frames);
  auto cam = open_fastest(p);
  ASSERT_TRUE(cam->start().is_ok());
  Frame fr;
  ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
  ASSERT_TRUE(cam->release(&fr).is_ok());
  const Status s = cam->next(&fr, milliseconds(0));
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_TRUE(contains(s.message(), "offset " + std::to_string(64 + 72 + 8) + ": frame 1"))
      << s.message();
  // Frame 1 is skipped; frame 2 (after frame 0 in time) plays.
  ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
  EXPECT_EQ(fr.timestamp_ns, frames[2].timestamp_ns);
  ASSERT_TRUE(cam->release(&fr).is_ok());
  EXPECT_TRUE(is_camera_end_of_stream(cam->next(&fr, milliseconds(0))));
}

TEST(Recording, DamagedFirstAndLastRecordsDoNotRefuseTheRecording) {
  const fs::path p = temp_dir() / "ends.pnrec";
  const auto frames = random_frames(4, 48, false, 6);
  record(p, yuyv_padded(), frames);
  std::vector<std::uint8_t> b = file_bytes(p);
  b[64] = 'X';           // frame 0's marker
  b[64 + 3 * 72] = 'X';  // frame 3's marker
  put_file_bytes(p, b);
  auto cam = open_fastest(p);
  ASSERT_NE(cam, nullptr);
  ASSERT_TRUE(cam->start().is_ok());
  Frame fr;
  EXPECT_FALSE(cam->next(&fr, milliseconds(0)).is_ok());
  for (int i : {1, 2}) {
    ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
    EXPECT_EQ(fr.timestamp_ns, frames[static_cast<std::size_t>(i)].timestamp_ns);
    ASSERT_TRUE(cam->release(&fr).is_ok());
  }
  EXPECT_FALSE(cam->next(&fr, milliseconds(0)).is_ok());
  EXPECT_TRUE(is_camera_end_of_stream(cam->next(&fr, milliseconds(0))));
}

TEST(Recording, HeaderFieldsAreCheckedOneByOne) {
  const fs::path p = temp_dir() / "h.pnrec";
  record(p, yuyv_padded(), random_frames(1, 48, false, 5));
  const std::vector<std::uint8_t> good = file_bytes(p);
  struct Case {
    std::size_t offset;
    std::uint8_t value;
    StatusCode code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {0, 'Q', StatusCode::kDataLoss, "offset 0: not a panonav recording"},
      {8, 2, StatusCode::kUnsupported, "offset 8: format version 2; this build reads version 1"},
      {12, 65, StatusCode::kDataLoss, "offset 12: header size 65, expected 64"},
      {16, 9, StatusCode::kDataLoss, "offset 16: unknown pixel format 9"},
      {20, 0, StatusCode::kDataLoss, "offset 20: width 0 outside 1..16384"},
      {24, 0, StatusCode::kDataLoss, "offset 24: height 0 outside 1..16384"},
      {28, 11, StatusCode::kDataLoss, "offset 28: row stride 11 outside 12..192"},
      {32, 47, StatusCode::kDataLoss,
       "offset 32: frame size 47, but yuyv 6x3 with stride 16 is 48"},
      {57, 1, StatusCode::kDataLoss, "offset 57: reserved byte is not zero"},
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> b = good;
    b[c.offset] = c.value;
    const auto r = parse_recording_header(b, "rec");
    EXPECT_EQ(r.status().code(), c.code) << c.message;
    EXPECT_EQ(r.status().message().rfind("rec: " + c.message, 0), 0u) << r.status().message();
  }
}

TEST(Recording, LoopingShiftsTimestampsAndSequenceByWholePasses) {
  const fs::path p = temp_dir() / "loop.pnrec";
  std::vector<Captured> frames;
  for (int i = 0; i < 3; ++i) {
    frames.push_back({std::vector<std::uint8_t>(48, static_cast<std::uint8_t>(i)),
                      1000000000 + i * 10000000, static_cast<std::uint64_t>(5 + i)});
  }
  record(p, yuyv_padded(), frames);
  auto cam = open_fastest(p, true);
  ASSERT_TRUE(cam->start().is_ok());
  for (int i = 0; i < 7; ++i) {
    Frame fr;
    ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
    EXPECT_EQ(fr.data[0], i % 3);
    EXPECT_EQ(fr.timestamp_ns, 1000000000 + i * 10000000) << i;  // a pass lasts 30 ms
    EXPECT_EQ(fr.sequence, static_cast<std::uint64_t>(5 + i)) << i;
    ASSERT_TRUE(cam->release(&fr).is_ok());
  }
}

TEST(Recording, RealTimePacingSleepsToTheRecordedTimestamps) {
  const fs::path p = temp_dir() / "paced.pnrec";
  std::vector<Captured> frames;
  for (int i = 0; i < 4; ++i) {
    frames.push_back({std::vector<std::uint8_t>(48, 1), i * 40000000LL, std::uint64_t(i)});
  }
  record(p, yuyv_padded(), frames);
  auto r = RecordingCamera::open(p.string(), {ReplayPacing::kRealTime, false});
  ASSERT_TRUE(r.is_ok());
  auto& cam = *r;
  ASSERT_TRUE(cam->start().is_ok());
  Frame fr;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(cam->next(&fr, milliseconds(1000)).is_ok());
  ASSERT_TRUE(cam->release(&fr).is_ok());
  // Frame 1 is due 40 ms after frame 0: a 5 ms timeout runs out first, and the frame stays.
  const Status early = cam->next(&fr, milliseconds(5));
  EXPECT_TRUE(is_camera_timeout(early)) << early.to_string();
  EXPECT_EQ(cam->stats().timeouts, 1u);
  for (std::uint64_t i = 1; i < 4; ++i) {
    ASSERT_TRUE(cam->next(&fr, milliseconds(1000)).is_ok());
    EXPECT_EQ(fr.sequence, i);
    const auto since = std::chrono::steady_clock::now() - t0;
    EXPECT_GE(since, milliseconds(40 * static_cast<int>(i)));
    ASSERT_TRUE(cam->release(&fr).is_ok());
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, milliseconds(1000));
}

TEST(Recording, TheWriterRefusesFramesThatDoNotFit) {
  const fs::path p = temp_dir() / "w.pnrec";
  auto w = RecordingWriter::create(p.string(), yuyv_padded());
  ASSERT_TRUE(w.is_ok());
  std::vector<std::uint8_t> px(48);
  Frame fr;
  fr.data = px.data();
  fr.bytes_used = 48;
  fr.format = PixelFormat::kYuyv;
  fr.width = 8;
  fr.height = 3;
  fr.row_stride = 16;
  Status s = (*w)->write(fr);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), p.string() + ": frame 0 is yuyv 8x3")) << s.message();
  fr.width = 6;
  fr.bytes_used = 40;
  EXPECT_EQ((*w)->write(fr).code(), StatusCode::kResourceExhausted);
  ASSERT_TRUE((*w)->close().is_ok());
  EXPECT_EQ((*w)->write(fr).code(), StatusCode::kFailedPrecondition);

  const auto missing = RecordingWriter::create("/nonexistent-dir/x.pnrec", yuyv_padded());
  EXPECT_TRUE(contains(missing.status().message(), "/nonexistent-dir/x.pnrec"));
  const auto nofile = RecordingCamera::open((temp_dir() / "none.pnrec").string());
  EXPECT_EQ(nofile.status().code(), StatusCode::kNotFound);
}

TEST(Recording, NextAndReleaseFollowTheCameraContract) {
  const fs::path p = temp_dir() / "c.pnrec";
  record(p, yuyv_padded(), random_frames(2, 48, false, 6));
  auto cam = open_fastest(p);
  Frame fr;
  EXPECT_EQ(cam->next(&fr, milliseconds(0)).code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(cam->start().is_ok());
  ASSERT_TRUE(cam->next(&fr, milliseconds(0)).is_ok());
  Frame other;
  EXPECT_EQ(cam->next(&other, milliseconds(0)).code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(cam->release(&fr).is_ok());
  EXPECT_EQ(cam->release(&fr).code(), StatusCode::kFailedPrecondition);
}

TEST(Recording, NoHeapAllocationPerFrame) {
  const fs::path p = temp_dir() / "alloc.pnrec";
  const CameraFormat f = yuyv_padded();
  const auto frames = random_frames(5, 48, false, 8);
  auto w = RecordingWriter::create(p.string(), f);
  ASSERT_TRUE(w.is_ok());
  Frame in;
  in.format = f.format;
  in.width = f.width;
  in.height = f.height;
  in.row_stride = f.row_stride;
  in.bytes_used = 48;
  std::uint64_t before = testing::allocation_count();
  for (int i = 0; i < 100; ++i) {
    in.data = frames[static_cast<std::size_t>(i % 5)].bytes.data();
    in.timestamp_ns = i * 1000;
    if (!(*w)->write(in).is_ok()) break;
  }
  EXPECT_EQ(testing::allocation_count() - before, 0u);
  ASSERT_TRUE((*w)->close().is_ok());

  auto cam = open_fastest(p, true);
  ASSERT_TRUE(cam->start().is_ok());
  before = testing::allocation_count();
  int delivered = 0;
  for (int i = 0; i < 300; ++i) {  // three passes
    Frame fr;
    if (!cam->next(&fr, milliseconds(0)).is_ok()) break;
    if (!cam->release(&fr).is_ok()) break;
    ++delivered;
  }
  EXPECT_EQ(testing::allocation_count() - before, 0u);
  EXPECT_EQ(delivered, 300);
}

}  // namespace
}  // namespace panonav::replay

namespace panonav::replay {
namespace {

TEST(Recording, TheWriterNeverOverwritesNorFollowsASymlink) {
  const fs::path d = temp_dir();
  const fs::path kept = d / "kept.pnrec";
  put_file_bytes(kept, {1, 2, 3});
  auto w = RecordingWriter::create(kept.string(), yuyv_padded());
  ASSERT_FALSE(w.is_ok());
  EXPECT_NE(w.status().message().find(kept.string() + ": exists"), std::string::npos)
      << w.status().message();
  EXPECT_EQ(file_bytes(kept), (std::vector<std::uint8_t>{1, 2, 3}));
  const fs::path link = d / "link.pnrec";
  fs::create_symlink(d / "elsewhere.pnrec", link);
  EXPECT_FALSE(RecordingWriter::create(link.string(), yuyv_padded()).is_ok());
  EXPECT_FALSE(fs::exists(d / "elsewhere.pnrec"));
}

}  // namespace
}  // namespace panonav::replay
