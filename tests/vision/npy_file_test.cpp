// SPDX-License-Identifier: Apache-2.0
#include "codecs/npy_file.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "codecs/file_bytes.hpp"
#include "fixture_path.hpp"
#include "scratch_dir.hpp"

namespace panonav::codecs {
namespace {

using panonav::testing::vision_fixture;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "npy_" + name;
}

// The format as documented by numpy (numpy.lib.format): magic "\x93NUMPY", major 1, minor 0,
// little-endian uint16 header length, an ASCII dict literal padded with spaces and ended by
// '\n' so that the data starts at a multiple of 64 bytes.
std::vector<std::uint8_t> documented_file(const std::string& dict, const std::string& data) {
  std::string header = dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string file = std::string("\x93NUMPY\x01\x00", 8);
  file += static_cast<char>(header.size() & 0xFF);
  file += static_cast<char>(header.size() >> 8);
  file += header + data;
  return {file.begin(), file.end()};
}

TEST(NpyWrite, Float32FileHasTheDocumentedBytes) {
  const std::array<std::size_t, 2> shape = {2, 3};
  const float values[6] = {0.0f, 1.0f, -2.0f, 0.5f, 1e-3f, 3.0e38f};
  const std::string path = temp_path("f32.npy");
  ASSERT_TRUE(write_npy_f32(path, shape, values).is_ok());
  Result<std::vector<std::uint8_t>> bytes = read_file_bytes(path);
  ASSERT_TRUE(bytes.is_ok());
  const std::string data(reinterpret_cast<const char*>(values), sizeof values);
  const std::vector<std::uint8_t> want =
      documented_file("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", data);
  EXPECT_EQ(*bytes, want);
  // The 59-character dict does not fit before byte 64, so the data starts at 128.
  ASSERT_EQ(bytes->size(), 128u + sizeof values);
  EXPECT_EQ((*bytes)[8], 118);  // header length 118, little-endian
  EXPECT_EQ((*bytes)[9], 0);
  EXPECT_EQ((*bytes)[127], '\n');
  // 0.5f is 0x3F000000, stored least significant byte first.
  EXPECT_EQ((*bytes)[128 + 12], 0x00);
  EXPECT_EQ((*bytes)[128 + 15], 0x3F);
  std::remove(path.c_str());
}

TEST(NpyWrite, Uint8OneDimensionalAndZeroDimensionalShapes) {
  const std::uint8_t values[3] = {1, 2, 250};
  Result<std::vector<std::uint8_t>> one =
      encode_npy(NpyDtype::kUint8, std::array<std::size_t, 1>{3}, values);
  ASSERT_TRUE(one.is_ok());
  EXPECT_EQ(*one, documented_file("{'descr': '|u1', 'fortran_order': False, 'shape': (3,), }",
                                  std::string("\x01\x02\xFA", 3)));
  Result<std::vector<std::uint8_t>> scalar =
      encode_npy(NpyDtype::kUint8, std::span<const std::size_t>(), std::span(values, 1));
  ASSERT_TRUE(scalar.is_ok());
  EXPECT_EQ(*scalar, documented_file("{'descr': '|u1', 'fortran_order': False, 'shape': (), }",
                                     std::string("\x01", 1)));
}

TEST(NpyWrite, HighRankHeaderStillAlignsTheData) {
  std::vector<std::size_t> shape(12, 1);
  shape[3] = 123456789;
  shape[11] = 0;
  Result<std::vector<std::uint8_t>> file = encode_npy(NpyDtype::kFloat32, shape, {});
  ASSERT_TRUE(file.is_ok());
  EXPECT_EQ(file->size() % 64, 0u);
  EXPECT_GT(file->size(), 64u);
  EXPECT_EQ(file->back(), '\n');
}

TEST(NpyWrite, RejectsDataThatDoesNotMatchTheShape) {
  const float values[5] = {};
  const Status s = write_npy_f32(temp_path("bad.npy"), std::array<std::size_t, 2>{2, 3}, values);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("bad.npy"), std::string::npos);
}

TEST(NpyRead, RoundTripsBothDtypes) {
  const std::array<std::size_t, 3> shape = {2, 1, 2};
  const float f[4] = {1.5f, -2.25f, 0.0f, 7.0f};
  const std::uint8_t u[4] = {0, 9, 128, 255};
  ASSERT_TRUE(write_npy_f32(temp_path("rt_f.npy"), shape, f).is_ok());
  ASSERT_TRUE(write_npy_u8(temp_path("rt_u.npy"), shape, u).is_ok());
  Result<NpyArray> a = read_npy(temp_path("rt_f.npy"));
  Result<NpyArray> b = read_npy(temp_path("rt_u.npy"));
  ASSERT_TRUE(a.is_ok() && b.is_ok());
  EXPECT_EQ(a->dtype, NpyDtype::kFloat32);
  EXPECT_EQ(a->shape, (std::vector<std::size_t>{2, 1, 2}));
  EXPECT_EQ(a->f32, (std::vector<float>{1.5f, -2.25f, 0.0f, 7.0f}));
  EXPECT_EQ(b->dtype, NpyDtype::kUint8);
  EXPECT_EQ(b->u8, (std::vector<std::uint8_t>{0, 9, 128, 255}));
  EXPECT_EQ(b->element_count(), 4u);
  std::remove(temp_path("rt_f.npy").c_str());
  std::remove(temp_path("rt_u.npy").c_str());
}

TEST(NpyRead, ReadsFilesWrittenByNumpy) {
  Result<NpyArray> f = read_npy(vision_fixture("npy/f32_2x3x4.npy"));
  ASSERT_TRUE(f.is_ok()) << f.status().to_string();
  EXPECT_EQ(f->shape, (std::vector<std::size_t>{2, 3, 4}));
  ASSERT_EQ(f->f32.size(), 24u);
  for (int i = 0; i < 24; ++i) EXPECT_EQ(f->f32[i], (static_cast<float>(i) - 7.5f) / 4.0f);

  Result<NpyArray> u = read_npy(vision_fixture("npy/u8_5.npy"));
  ASSERT_TRUE(u.is_ok()) << u.status().to_string();
  EXPECT_EQ(u->shape, (std::vector<std::size_t>{5}));
  EXPECT_EQ(u->u8, (std::vector<std::uint8_t>{0, 1, 127, 128, 255}));

  Result<NpyArray> s = read_npy(vision_fixture("npy/f32_scalar.npy"));
  ASSERT_TRUE(s.is_ok()) << s.status().to_string();
  EXPECT_TRUE(s->shape.empty());
  EXPECT_EQ(s->f32, (std::vector<float>{3.25f}));

  Result<NpyArray> e = read_npy(vision_fixture("npy/u8_0x3.npy"));
  ASSERT_TRUE(e.is_ok()) << e.status().to_string();
  EXPECT_EQ(e->shape, (std::vector<std::size_t>{0, 3}));
  EXPECT_TRUE(e->u8.empty());

  Result<NpyArray> v2 = read_npy(vision_fixture("npy/u8_v2_2x2.npy"));
  ASSERT_TRUE(v2.is_ok()) << v2.status().to_string();
  EXPECT_EQ(v2->u8, (std::vector<std::uint8_t>{1, 2, 3, 4}));
}

TEST(NpyRead, UnsupportedLayoutsSayWhy) {
  const struct {
    const char* file;
    const char* says;
  } cases[] = {{"npy/f64_3.npy", "'<f8'"},
               {"npy/f32_fortran_2x3.npy", "Fortran"},
               {"npy/f32_big_endian_3.npy", "big-endian"}};
  for (const auto& c : cases) {
    const Result<NpyArray> r = read_npy(vision_fixture(c.file));
    EXPECT_EQ(r.status().code(), StatusCode::kUnsupported) << c.file;
    EXPECT_NE(r.status().message().find(c.says), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(c.file), std::string::npos) << r.status().message();
  }
}

TEST(NpyRead, MissingFileIsNotFound) {
  const Result<NpyArray> r = read_npy(temp_path("does_not_exist.npy"));
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("does_not_exist.npy"), std::string::npos);
}

TEST(NpyRead, EveryTruncationIsAnErrorNotACrash) {
  Result<std::vector<std::uint8_t>> full = read_file_bytes(vision_fixture("npy/f32_2x3x4.npy"));
  ASSERT_TRUE(full.is_ok());
  for (std::size_t n = 0; n < full->size(); ++n) {
    const Result<NpyArray> r = parse_npy(std::span(full->data(), n), "cut.npy");
    ASSERT_EQ(r.status().code(), StatusCode::kDataLoss) << n << " bytes";
    ASSERT_NE(r.status().message().find("cut.npy"), std::string::npos);
  }
  std::vector<std::uint8_t> longer = *full;
  longer.push_back(0);
  EXPECT_EQ(parse_npy(longer, "long.npy").status().code(), StatusCode::kDataLoss);
}

TEST(NpyRead, MalformedHeadersAreDataLoss) {
  const char* dicts[] = {
      "{'descr': '<f4', 'fortran_order': False, }",                       // no shape
      "{'descr': '<f4', 'fortran_order': False, 'shape': (2, -3), }",     // negative
      "{'descr': '<f4', 'fortran_order': Maybe, 'shape': (2,), }",        // not a bool
      "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), 'x': 1}",  // unknown key
      "['descr', '<f4']",                                                 // not a dict
      "{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999999,), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (4294967296, 4294967296), }",
  };
  for (const char* d : dicts) {
    const Result<NpyArray> r = parse_npy(documented_file(d, std::string(8, '\0')), "h.npy");
    EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << d;
  }
  // Any key order and spacing that Python accepts, as other writers may produce.
  const Result<NpyArray> ok =
      parse_npy(documented_file("{\"shape\":(2,),\"fortran_order\":True,\"descr\":\"<f4\"}",
                                std::string(8, '\0')),
                "h.npy");
  EXPECT_TRUE(ok.is_ok()) << ok.status().to_string();
}

TEST(NpyRead, BadMagicAndVersion) {
  std::vector<std::uint8_t> f =
      documented_file("{'descr': '|u1', 'fortran_order': False, 'shape': (1,), }", "x");
  std::vector<std::uint8_t> bad = f;
  bad[1] = 'M';
  EXPECT_EQ(parse_npy(bad, "m.npy").status().code(), StatusCode::kDataLoss);
  bad = f;
  bad[6] = 9;
  EXPECT_EQ(parse_npy(bad, "v.npy").status().code(), StatusCode::kUnsupported);
}

// Readers are bounded and typed before they read: no hang on a FIFO, no endless read of
// /dev/zero, no huge allocation for a file or a header that declares more than it holds.
void expect_refused(const Status& s, const std::string& path, const std::string& what) {
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.to_string();
  EXPECT_EQ(s.message().rfind(path + ": ", 0), 0u) << s.message();
  EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
}

TEST(NpyFileRules, DevZeroAFolderAndAFifoAreRefusedUnread) {
  expect_refused(read_npy("/dev/zero").status(), "/dev/zero", "is a character device");
  testing::ScratchDir dir;
  expect_refused(read_npy(dir.path()).status(), dir.path(), "is a folder");
  const std::string fifo = dir.file("depth.npy");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Status s;
  EXPECT_TRUE(testing::returns_within([&] { s = read_npy(fifo).status(); }, fifo, 3.0))
      << "read_npy blocked in open()";
  expect_refused(s, fifo, "is a FIFO");
}

TEST(NpyFileRules, AFileBeyondTheBoundIsRefusedUnread) {
  testing::ScratchDir dir;
  const std::string big = dir.file("depth.npy");
  ASSERT_TRUE(testing::make_sparse_file(big, kMaxNpyFileBytes + 1));
  expect_refused(read_npy(big).status(), big,
                 std::to_string(kMaxNpyFileBytes + 1) + " bytes, more than the " +
                     std::to_string(kMaxNpyFileBytes));
  // A caller may bound it tighter.
  ASSERT_TRUE(
      write_npy_u8(big, std::array<std::size_t, 1>{100}, std::vector<std::uint8_t>(100)).is_ok());
  expect_refused(read_npy(big, 99).status(), big, "more than the 99");
  EXPECT_TRUE(read_npy(big).is_ok());
}

TEST(NpyFileRules, AHeaderDeclaringMoreThanTheFileHoldsIsRefusedBeforeAllocating) {
  testing::ScratchDir dir;
  const std::string path = dir.file("depth.npy");
  // 10^10 float32 elements (40 GB) declared in a 128-byte file.
  const std::vector<std::uint8_t> file =
      documented_file("{'descr': '<f4', 'fortran_order': False, 'shape': (100000, 100000), }", "");
  ASSERT_TRUE(write_file_bytes(path, file).is_ok());
  const Result<NpyArray> r = read_npy(path);
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << r.status().to_string();
  EXPECT_NE(r.status().message().find("needs 40000000000 data bytes, file has 0"),
            std::string::npos)
      << r.status().message();
}

// Writers: never through a symlink or onto an input, an existing file replaced atomically.
TEST(NpyFileRules, WritersRefuseSymlinksAndInputs) {
  testing::ScratchDir dir;
  const std::string target = dir.file("precious.txt");
  const std::string link = dir.file("depth.npy");
  testing::write_text(target, "keep me");
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  const std::array<std::size_t, 1> shape = {2};
  const float f[2] = {1.0f, 2.0f};
  const std::uint8_t u[2] = {1, 2};
  expect_refused(write_npy_f32(link, shape, f), link, "is a symlink");
  expect_refused(write_npy_u8(link, shape, u), link, "is a symlink");
  EXPECT_EQ(testing::read_text(target), "keep me");

  const std::string input = dir.file("labels.npy");
  ASSERT_TRUE(write_npy_u8(input, shape, u).is_ok());
  const std::string before = testing::read_text(input);
  const std::vector<std::string> inputs = {input};
  expect_refused(write_npy_f32(input, shape, f, inputs), input, "is the input");
  EXPECT_EQ(testing::read_text(input), before);
  EXPECT_EQ(dir.names(), (std::set<std::string>{"depth.npy", "labels.npy", "precious.txt"}));
}

TEST(NpyFileRules, AnExistingFileIsReplacedAtomically) {
  testing::ScratchDir dir;
  const std::string out = dir.file("depth.npy");
  const std::string old_copy = dir.file("old_depth.npy");
  testing::write_text(out, "the previous run's file");
  ASSERT_EQ(::link(out.c_str(), old_copy.c_str()), 0);
  const float f[3] = {1.0f, 2.0f, 3.0f};
  ASSERT_TRUE(write_npy_f32(out, std::array<std::size_t, 1>{3}, f).is_ok());
  EXPECT_EQ(testing::read_text(old_copy), "the previous run's file");
  const Result<NpyArray> back = read_npy(out);
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  EXPECT_EQ(back->f32, (std::vector<float>{1.0f, 2.0f, 3.0f}));
  EXPECT_EQ(dir.names(), (std::set<std::string>{"depth.npy", "old_depth.npy"}));
}

}  // namespace
}  // namespace panonav::codecs
