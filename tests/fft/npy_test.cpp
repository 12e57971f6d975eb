// SPDX-License-Identifier: Apache-2.0
// tests/common/npy.hpp against files written by numpy (tests/fixtures/fft/make_golden.py).
#include "common/npy.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace panonav::testing {
namespace {

const std::string kDir = PANONAV_FIXTURE_DIR "/fft/";

using Shape = std::vector<std::size_t>;

std::vector<float> expected_f32() {
  std::vector<float> v;
  for (int i = 0; i < 24; ++i) v.push_back(0.5f * static_cast<float>(i) - 3.0f);
  return v;
}

TEST(Npy, ReadsFloat32InFormatVersions1And2) {
  for (const char* name : {"npy_f32_v1.npy", "npy_f32_v2.npy"}) {
    auto r = read_npy<float>(kDir + name);
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    EXPECT_EQ(r->shape, (Shape{2, 3, 4})) << name;
    EXPECT_EQ(r->data, expected_f32()) << name;
  }
}

TEST(Npy, ReadsUint8AndInt32) {
  auto u8 = read_npy<std::uint8_t>(kDir + "npy_u8.npy");
  ASSERT_TRUE(u8.is_ok()) << u8.status().to_string();
  EXPECT_EQ(u8->shape, (Shape{10}));
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(u8->data[i], 25 * i);
  auto i32 = read_npy<std::int32_t>(kDir + "npy_i32.npy");
  ASSERT_TRUE(i32.is_ok()) << i32.status().to_string();
  EXPECT_EQ(i32->shape, (Shape{3, 2}));
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(i32->data[i], 1000 * static_cast<int>(i) - 2500);
}

TEST(Npy, ReadsZeroDimensionalAndEmptyArrays) {
  auto scalar = read_npy<float>(kDir + "npy_f32_scalar.npy");
  ASSERT_TRUE(scalar.is_ok()) << scalar.status().to_string();
  EXPECT_TRUE(scalar->shape.empty());
  EXPECT_EQ(scalar->data, std::vector<float>{1.5f});
  auto empty = read_npy<float>(kDir + "npy_f32_empty.npy");
  ASSERT_TRUE(empty.is_ok()) << empty.status().to_string();
  EXPECT_EQ(empty->shape, (Shape{0, 4}));
  EXPECT_TRUE(empty->data.empty());
}

void expect_refused(const Status& s, StatusCode code, const std::string& fragment) {
  EXPECT_EQ(s.code(), code) << s.to_string();
  EXPECT_NE(s.message().find(fragment), std::string::npos) << s.message();
}

TEST(Npy, RefusesWhatItCannotRepresent) {
  expect_refused(read_npy<float>(kDir + "npy_f64.npy").status(), StatusCode::kUnsupported,
                 "dtype '<f8', expected '<f4'");
  expect_refused(read_npy<float>(kDir + "npy_f32_be.npy").status(), StatusCode::kUnsupported,
                 "dtype '>f4'");
  expect_refused(read_npy<float>(kDir + "npy_f32_fortran.npy").status(), StatusCode::kUnsupported,
                 "Fortran-order");
  expect_refused(read_npy<float>(kDir + "npy_f32_v3.npy").status(), StatusCode::kUnsupported,
                 "version 3.0");
  expect_refused(read_npy<std::int32_t>(kDir + "npy_f32_v1.npy").status(), StatusCode::kUnsupported,
                 "expected '<i4'");
  expect_refused(read_npy<float>(kDir + "no_such_file.npy").status(), StatusCode::kNotFound,
                 "no_such_file.npy");
}

TEST(Npy, RefusesDamagedFiles) {
  auto bytes = read_file_bytes(kDir + "npy_f32_v1.npy");
  ASSERT_TRUE(bytes.is_ok());
  const std::vector<std::byte>& good = *bytes;
  auto parse = [](std::vector<std::byte> b) { return parse_npy<float>(b, "x.npy").status(); };

  expect_refused(parse({good.begin(), good.end() - 4}), StatusCode::kDataLoss,
                 "needs 96 data bytes, file has 92");
  std::vector<std::byte> longer = good;
  longer.push_back(std::byte{0});
  expect_refused(parse(longer), StatusCode::kDataLoss, "file has 97");
  expect_refused(parse({good.begin(), good.begin() + 40}), StatusCode::kDataLoss,
                 "truncated header");
  std::vector<std::byte> magic = good;
  magic[1] = std::byte{'X'};
  expect_refused(parse(magic), StatusCode::kDataLoss, "bad magic");
  expect_refused(parse({}), StatusCode::kDataLoss, "bad magic");
}

TEST(Npy, WritesWhatNumpySaveWritesByteForByte) {
  for (const auto& [name, shape] : {std::pair{"npy_f32_v1.npy", Shape{2, 3, 4}}}) {
    auto want = read_file_bytes(kDir + name);
    ASSERT_TRUE(want.is_ok());
    const std::vector<float> v = expected_f32();
    auto got = encode_npy<float>(shape, v);
    ASSERT_TRUE(got.is_ok()) << got.status().to_string();
    EXPECT_EQ(*got, *want);
  }
  std::vector<std::uint8_t> u8;
  for (int i = 0; i < 10; ++i) u8.push_back(static_cast<std::uint8_t>(25 * i));
  auto got_u8 = encode_npy<std::uint8_t>(Shape{10}, u8);
  ASSERT_TRUE(got_u8.is_ok());
  EXPECT_EQ(*got_u8, *read_file_bytes(kDir + "npy_u8.npy"));
  std::vector<std::int32_t> i32;
  for (int i = 0; i < 6; ++i) i32.push_back(1000 * i - 2500);
  auto got_i32 = encode_npy<std::int32_t>(Shape{3, 2}, i32);
  ASSERT_TRUE(got_i32.is_ok());
  EXPECT_EQ(*got_i32, *read_file_bytes(kDir + "npy_i32.npy"));
  const std::vector<float> one = {1.5f};
  auto got_scalar = encode_npy<float>(Shape{}, one);
  ASSERT_TRUE(got_scalar.is_ok());
  EXPECT_EQ(*got_scalar, *read_file_bytes(kDir + "npy_f32_scalar.npy"));
}

TEST(Npy, WriteThenReadRoundTripsAndRejectsAShapeMismatch) {
  const std::string path = ::testing::TempDir() + "npy_roundtrip.npy";
  std::vector<float> v(5 * 7);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i) * 0.25f - 1.0f;
  ASSERT_TRUE(write_npy<float>(path, Shape{5, 7}, v).is_ok());
  auto back = read_npy<float>(path);
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  EXPECT_EQ(back->shape, (Shape{5, 7}));
  EXPECT_EQ(back->data, v);
  std::remove(path.c_str());
  expect_refused(write_npy<float>(path, Shape{4, 7}, v), StatusCode::kInvalidArgument,
                 "holds 28 elements, data has 35");
}

}  // namespace
}  // namespace panonav::testing
