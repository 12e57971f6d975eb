// SPDX-License-Identifier: Apache-2.0
// The container layer alone: small hand-made files, one defect each.
#include "model/safetensors.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "model/safetensors_builder.hpp"

namespace panonav {
namespace {

using testing::as_span;
using testing::BuiltTensor;
using testing::SafetensorsBuilder;

// Two small F32 tensors and one I64: 24 + 8 + 16 = 48 data bytes.
SafetensorsBuilder small_file() {
  std::mt19937 rng(7);
  SafetensorsBuilder b;
  b.metadata("note", "hello");
  b.add_f32("a", {2, 3}, rng);
  b.add_f32("b", {2}, rng);
  b.add({"c", "I64", {2}, testing::random_bytes(16, rng)});
  return b;
}

Status parse_status(const SafetensorsBuilder& b) {
  const std::vector<std::byte> bytes = b.build();
  return parse_safetensors(as_span(bytes), "t.safetensors").status();
}

// Asserts the code and that every fragment appears in the message.
void expect_error(const Status& s, StatusCode code, std::initializer_list<const char*> parts) {
  EXPECT_EQ(s.code(), code) << s.to_string();
  EXPECT_NE(s.message().find("t.safetensors: "), std::string::npos) << s.message();
  for (const char* p : parts) EXPECT_NE(s.message().find(p), std::string::npos) << s.message();
}

TEST(Safetensors, ParsesTensorsAndMetadata) {
  const SafetensorsBuilder b = small_file();
  const std::vector<std::byte> bytes = b.build();
  Result<SafetensorsFile> r = parse_safetensors(as_span(bytes), "t.safetensors");
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_TRUE(r->has_metadata);
  ASSERT_NE(r->find_metadata("note"), nullptr);
  EXPECT_EQ(*r->find_metadata("note"), "hello");
  EXPECT_EQ(r->find_metadata("panonav"), nullptr);
  ASSERT_EQ(r->tensors.size(), 3u);
  const std::size_t data_start = 8 + b.header_json().size();
  std::size_t offset = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const TensorInfo& t = r->tensors[i];
    EXPECT_EQ(t.name, b.tensors()[i].name);
    EXPECT_EQ(t.shape, b.tensors()[i].shape);
    ASSERT_EQ(t.data.size(), b.tensors()[i].data.size());
    EXPECT_EQ(t.data.data(), bytes.data() + data_start + offset);
    EXPECT_EQ(std::memcmp(t.data.data(), b.tensors()[i].data.data(), t.data.size()), 0);
    offset += t.data.size();
  }
  EXPECT_EQ(r->tensors[0].dtype, DType::kF32);
  EXPECT_EQ(r->tensors[0].element_count(), 6);
  EXPECT_EQ(r->tensors[2].dtype, DType::kI64);
}

TEST(Safetensors, EveryDtypeHasItsSize) {
  const std::pair<const char*, std::size_t> dtypes[] = {
      {"F32", 4}, {"F16", 2}, {"BF16", 2}, {"I8", 1},  {"U8", 1},
      {"I16", 2}, {"I32", 4}, {"I64", 8},  {"F64", 8}, {"BOOL", 1}};
  std::mt19937 rng(1);
  SafetensorsBuilder b;
  for (const auto& [name, size] : dtypes) {
    b.add({std::string("t_") + name, name, {3}, testing::random_bytes(3 * size, rng)});
  }
  const std::vector<std::byte> bytes = b.build();
  Result<SafetensorsFile> r = parse_safetensors(as_span(bytes), "t.safetensors");
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_FALSE(r->has_metadata);
  ASSERT_EQ(r->tensors.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_STREQ(dtype_name(r->tensors[i].dtype), dtypes[i].first);
    EXPECT_EQ(dtype_size(r->tensors[i].dtype), dtypes[i].second);
    EXPECT_EQ(r->tensors[i].data.size(), 3 * dtypes[i].second);
  }
  // A wrong size for any one of them is caught: BOOL is one byte, not four.
  SafetensorsBuilder bad;
  bad.add({"flag", "BOOL", {3}, testing::random_bytes(12, rng)});
  expect_error(parse_status(bad), StatusCode::kDataLoss, {"'flag'", "expected 3"});
}

TEST(Safetensors, ZeroSizeTensorsAndEmptyHeader) {
  std::mt19937 rng(3);
  SafetensorsBuilder b;
  b.add_f32("x", {2}, rng);
  b.add({"empty", "F32", {0, 5}, {}});
  b.add({"scalar", "F32", {}, testing::random_bytes(4, rng)});
  const std::vector<std::byte> bytes = b.build();
  Result<SafetensorsFile> r = parse_safetensors(as_span(bytes), "t.safetensors");
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ(r->tensors[1].element_count(), 0);
  EXPECT_EQ(r->tensors[2].element_count(), 1);

  SafetensorsBuilder none;
  none.raw_header = "{}";
  Result<SafetensorsFile> e = parse_safetensors(as_span(none.build()), "t.safetensors");
  ASSERT_TRUE(e.is_ok()) << e.status().to_string();
  EXPECT_TRUE(e->tensors.empty());
}

TEST(Safetensors, TruncatedInsideTheLength) {
  const std::vector<std::byte> bytes = small_file().build();
  for (std::size_t cut : {0u, 1u, 7u}) {
    const Status s = parse_safetensors({bytes.data(), cut}, "t.safetensors").status();
    expect_error(s, StatusCode::kDataLoss,
                 {"truncated", ("file has " + std::to_string(cut) + " bytes").c_str()});
  }
}

TEST(Safetensors, HeaderLengthBeyondTheFile) {
  SafetensorsBuilder b = small_file();
  const std::size_t real = b.header_json().size();
  b.header_length = real + 1000;
  const std::size_t after_len = real + 48;
  expect_error(parse_status(b), StatusCode::kDataLoss,
               {"truncated", std::to_string(real + 1000).c_str(),
                ("file has " + std::to_string(after_len)).c_str()});
}

TEST(Safetensors, HeaderLengthOverTheLimit) {
  SafetensorsBuilder b = small_file();
  b.header_length = kMaxSafetensorsHeaderBytes + 1;
  expect_error(parse_status(b), StatusCode::kDataLoss, {"exceeds the limit", "104857601"});
  b.header_length = ~std::uint64_t{0};  // would overflow 8 + N
  expect_error(parse_status(b), StatusCode::kDataLoss, {"exceeds the limit"});
}

TEST(Safetensors, HugeShapeArrayIsRefusedWhileParsing) {
  SafetensorsBuilder b = small_file();
  std::string shape = "[1";
  for (int i = 0; i < (1 << 18); ++i) shape += ",1";
  b.raw_shape["a"] = shape + "]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"not valid JSON", "more than 262144"});
}

TEST(Safetensors, BadJson) {
  SafetensorsBuilder b = small_file();
  b.raw_header = R"({"a": {"dtype": "F32", "shape": [2, 3], "data_offsets": [0, 24]},})";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"not valid JSON", "at byte 65"});
  b.raw_header = "[1, 2]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"JSON object", "an array"});
  b.raw_header = "";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"not valid JSON", "end of input"});
}

TEST(Safetensors, DuplicateTensorName) {
  SafetensorsBuilder b;
  b.raw_header = R"({"w":{"dtype":"U8","shape":[1],"data_offsets":[0,1]},)"
                 R"("w":{"dtype":"U8","shape":[1],"data_offsets":[1,2]}})";
  b.trailing_bytes = 2;
  expect_error(parse_status(b), StatusCode::kDataLoss, {"duplicate key \"w\""});
}

TEST(Safetensors, TruncatedData) {
  const SafetensorsBuilder b = small_file();
  const std::vector<std::byte> bytes = b.build();
  const std::size_t header_end = 8 + b.header_json().size();
  for (std::size_t missing : {1u, 16u, 47u}) {
    const Status s =
        parse_safetensors({bytes.data(), bytes.size() - missing}, "t.safetensors").status();
    expect_error(s, StatusCode::kDataLoss,
                 {"truncated: header says 48 bytes of data, file has ",
                  std::to_string(48 - missing).c_str(), "tensor 'c'"});
  }
  // Cut inside the header: the length prefix promises more header than there is.
  const Status s = parse_safetensors({bytes.data(), header_end - 10}, "t.safetensors").status();
  expect_error(s, StatusCode::kDataLoss, {"truncated: header length says"});
}

TEST(Safetensors, OffsetsOutOfRange) {
  SafetensorsBuilder b = small_file();
  b.raw_offsets["b"] = "[24, 1000032]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'b'", "expected 8"});
  b.raw_offsets["b"] = "[1000000, 1000008]";
  expect_error(parse_status(b), StatusCode::kDataLoss,
               {"truncated: header says 1000008 bytes", "tensor 'b'"});
  b.raw_offsets["b"] = "[32, 24]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'b'", "end before they begin"});
  b.raw_offsets["b"] = "[-8, 0]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'b'", "data_offsets", "-8"});
  b.raw_offsets["b"] = "[24]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'b'", "[begin, end]", "1 entries"});
  b.raw_offsets["b"] = "[24.0, 32]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'b'", "integer", "24.0"});
  b.raw_offsets["b"] = "[24, 18446744073709551616]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'b'", "18446744073709551616"});
  b.raw_offsets["b"] = "\"24-32\"";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'b'", "a string"});
}

TEST(Safetensors, OverlappingTensors) {
  SafetensorsBuilder b = small_file();
  // b moves onto the end of a; c keeps its place, so the data is still fully covered.
  b.raw_offsets["b"] = "[16, 24]";
  b.trailing_bytes = 0;
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'a' [0,24]", "'b' [16,24]", "overlap"});
  b.raw_offsets["b"] = "[0, 8]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'a'", "'b'", "overlap"});
}

TEST(Safetensors, HolesAndTrailingBytes) {
  SafetensorsBuilder b = small_file();
  b.raw_offsets["c"] = "[40, 56]";
  b.trailing_bytes = 8;
  expect_error(parse_status(b), StatusCode::kDataLoss, {"[32,40)", "tensor 'c'", "no tensor"});
  SafetensorsBuilder t = small_file();
  t.trailing_bytes = 3;
  expect_error(parse_status(t), StatusCode::kDataLoss,
               {"[48,51) after the last tensor 'c'", "no tensor"});
}

TEST(Safetensors, ByteCountMustMatchShape) {
  SafetensorsBuilder b = small_file();
  b.raw_shape["a"] = "[2, 4]";
  expect_error(parse_status(b), StatusCode::kDataLoss,
               {"tensor 'a'", "span 24 bytes, expected 32", "F32 [2,4]"});
}

TEST(Safetensors, UnknownDtype) {
  SafetensorsBuilder b = small_file();
  b.tensors()[1].dtype = "F8_E4M3";
  const Status s = parse_status(b);
  expect_error(s, StatusCode::kUnsupported, {"tensor 'b'", "'F8_E4M3'", "F32, F16, BF16"});
  b.tensors()[1].dtype = "f32";  // dtype names are case-sensitive
  expect_error(parse_status(b), StatusCode::kUnsupported, {"'f32'"});
}

TEST(Safetensors, BadShapes) {
  SafetensorsBuilder b = small_file();
  b.raw_shape["a"] = "[2, -3]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"tensor 'a'", "entry 1", "found -3"});
  b.raw_shape["a"] = "[2, 1.5]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"tensor 'a'", "found 1.5"});
  b.raw_shape["a"] = "[2, \"3\"]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"tensor 'a'", "a string"});
  b.raw_shape["a"] = "{}";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"tensor 'a'", "'shape'", "an object"});
  // 2^32 * 2^32 = 2^64 elements: more than int64 holds.
  b.raw_shape["a"] = "[4294967296, 4294967296]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"tensor 'a'", "64 bits"});
  // 2^62 elements fit, but 2^62 * 4 bytes does not.
  b.raw_shape["a"] = "[4611686018427387904]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"tensor 'a'", "more bytes"});
  b.raw_shape["a"] = "[9223372036854775808]";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"tensor 'a'", "9223372036854775808"});
}

TEST(Safetensors, EntryFields) {
  SafetensorsBuilder b = small_file();
  b.extra_field["b"] = R"("offsets": [1, 2])";
  expect_error(parse_status(b), StatusCode::kDataLoss,
               {"tensor 'b'", "unexpected field 'offsets'"});

  SafetensorsBuilder m;
  m.raw_header = R"({"w": {"shape": [1], "data_offsets": [0, 1]}})";
  m.trailing_bytes = 1;
  expect_error(parse_status(m), StatusCode::kDataLoss, {"tensor 'w'", "missing field 'dtype'"});
  m.raw_header = R"({"w": {"dtype": "U8", "data_offsets": [0, 1]}})";
  expect_error(parse_status(m), StatusCode::kDataLoss, {"tensor 'w'", "missing field 'shape'"});
  m.raw_header = R"({"w": {"dtype": "U8", "shape": [1]}})";
  expect_error(parse_status(m), StatusCode::kDataLoss, {"'w'", "missing field 'data_offsets'"});
  m.raw_header = R"({"w": {"dtype": 5, "shape": [1], "data_offsets": [0, 1]}})";
  expect_error(parse_status(m), StatusCode::kDataLoss, {"'w'", "'dtype' must be a string"});
  m.raw_header = R"({"w": [0, 1]})";
  expect_error(parse_status(m), StatusCode::kDataLoss, {"tensor 'w'", "found an array"});
}

TEST(Safetensors, MetadataMustBeAnObjectOfStrings) {
  SafetensorsBuilder b = small_file();
  b.raw_metadata = R"(["x"])";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'__metadata__'", "an array"});
  b.raw_metadata = R"({"ok": "1", "n": 2})";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'__metadata__'", "'n'", "a number"});
  b.raw_metadata = R"({"deep": {"k": "v"}})";
  expect_error(parse_status(b), StatusCode::kDataLoss, {"'deep'", "an object"});
  b.raw_metadata = "{}";
  const std::vector<std::byte> bytes = b.build();
  Result<SafetensorsFile> r = parse_safetensors(as_span(bytes), "t.safetensors");
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_TRUE(r->has_metadata);
  EXPECT_TRUE(r->metadata.empty());
}

TEST(Safetensors, ElementCountFlagsOverflow) {
  TensorInfo t;
  t.shape = {3, 4, 5};
  EXPECT_EQ(t.element_count(), 60);
  t.shape = {};
  EXPECT_EQ(t.element_count(), 1);
  t.shape = {INT64_MAX, 2};
  EXPECT_EQ(t.element_count(), -1);
  t.shape = {-1, 2};
  EXPECT_EQ(t.element_count(), -1);
}

}  // namespace
}  // namespace panonav
