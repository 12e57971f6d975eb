// SPDX-License-Identifier: Apache-2.0
// Model::from_bytes / Model::load on whole model files: valid ones round-trip every byte,
// and each kind of defect is refused with the code and a message naming the culprit.
#include "panonav/model.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "model/safetensors_builder.hpp"

namespace panonav {
namespace {

using testing::as_span;
using testing::ConfigJson;
using testing::model_builder;
using testing::SafetensorsBuilder;
using testing::tiny_config;

constexpr const char* kSource = "tiny.safetensors";

Result<Model> load_built(const SafetensorsBuilder& b, std::vector<std::byte>& storage) {
  storage = b.build();
  return Model::from_bytes(as_span(storage), kSource);
}

// Builds, loads, expects failure with `code`; returns the message.
std::string load_error(const SafetensorsBuilder& b, StatusCode code) {
  std::vector<std::byte> storage;
  Result<Model> r = load_built(b, storage);
  EXPECT_FALSE(r.is_ok());
  if (r.is_ok()) return "";
  EXPECT_EQ(r.status().code(), code) << r.status().to_string();
  EXPECT_EQ(r.status().message().rfind(std::string(kSource) + ": ", 0), 0u) << r.status().message();
  return r.status().message();
}

void expect_matches_builder(const Model& m, const SafetensorsBuilder& b, const FredsnetConfig& c) {
  const std::vector<TensorSpec> specs = expected_tensors(c);
  ASSERT_EQ(m.tensors().size(), specs.size());
  ASSERT_EQ(b.tensors().size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const TensorInfo& t = m.tensors()[i];
    const testing::BuiltTensor& w = b.tensors()[i];
    EXPECT_EQ(t.name, specs[i].name);
    EXPECT_EQ(t.name, w.name);
    EXPECT_EQ(t.dtype, DType::kF32);
    EXPECT_EQ(t.shape, w.shape);
    ASSERT_EQ(t.data.size(), w.data.size()) << t.name;
    EXPECT_EQ(std::memcmp(t.data.data(), w.data.data(), w.data.size()), 0) << t.name;
    EXPECT_EQ(m.find(t.name), &t);
  }
  EXPECT_EQ(m.find("no.such.tensor"), nullptr);
  EXPECT_EQ(m.find(""), nullptr);
  EXPECT_EQ(m.config().backbone, c.backbone);
  EXPECT_EQ(m.config().stage_planes, c.stage_planes);
  EXPECT_EQ(m.config().latent, c.latent);
  EXPECT_EQ(m.config().decoder_tail, c.decoder_tail);
  EXPECT_EQ(m.config().head_width, c.head_width);
  EXPECT_EQ(m.config().input_h, c.input_h);
  EXPECT_EQ(m.config().input_w, c.input_w);
  EXPECT_EQ(m.config().mean, c.mean);
  EXPECT_EQ(m.config().std, c.std);
  EXPECT_EQ(m.config().class_names, c.class_names);
}

class ValidModel : public ::testing::TestWithParam<Backbone> {};

TEST_P(ValidModel, LoadsAndEveryTensorMatchesWhatWasWritten) {
  const FredsnetConfig c = tiny_config(GetParam());
  const SafetensorsBuilder b = model_builder(c, 42);
  std::vector<std::byte> storage;
  Result<Model> r = load_built(b, storage);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ(r->source_name(), kSource);
  expect_matches_builder(*r, b, c);
  // The data is not copied: spans point into the caller's bytes.
  const TensorInfo& first = r->tensors().front();
  EXPECT_GE(first.data.data(), storage.data());
  EXPECT_LT(first.data.data(), storage.data() + storage.size());
}

INSTANTIATE_TEST_SUITE_P(Backbones, ValidModel,
                         ::testing::Values(Backbone::kResNet18, Backbone::kResNet34,
                                           Backbone::kResNet50));

TEST(Model, HeaderOrderDoesNotMatter) {
  const FredsnetConfig c = tiny_config();
  SafetensorsBuilder b = model_builder(c, 5);
  std::reverse(b.tensors().begin(), b.tensors().end());
  std::vector<std::byte> storage;
  Result<Model> r = load_built(b, storage);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  // tensors() follows the forward order whatever the file's order.
  EXPECT_EQ(r->tensors().front().name, expected_tensors(c).front().name);
  const testing::BuiltTensor& last_written = b.tensors().front();
  const TensorInfo* t = r->find(last_written.name);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(std::memcmp(t->data.data(), last_written.data.data(), t->data.size()), 0);
}

TEST(Model, MoveKeepsTheTensors) {
  const FredsnetConfig c = tiny_config();
  const SafetensorsBuilder b = model_builder(c, 9);
  std::vector<std::byte> storage;
  Result<Model> r = load_built(b, storage);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  Model a = std::move(r).value();
  Model moved(std::move(a));
  expect_matches_builder(moved, b, c);
  std::vector<std::byte> storage2;
  Result<Model> r2 = load_built(model_builder(tiny_config(Backbone::kResNet34), 10), storage2);
  ASSERT_TRUE(r2.is_ok());
  moved = std::move(r2).value();
  EXPECT_EQ(moved.config().backbone, Backbone::kResNet34);
}

class TempFile {
 public:
  explicit TempFile(const std::vector<std::byte>& bytes) {
    path_ = ::testing::TempDir() + "panonav_model_test_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter_++) + ".safetensors";
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    EXPECT_NE(f, nullptr) << path_;
    if (f == nullptr) return;
    // An empty vector's data() may be null, which fwrite must not be given.
    if (!bytes.empty()) {
      EXPECT_EQ(std::fwrite(bytes.data(), 1, bytes.size(), f), bytes.size());
    }
    std::fclose(f);
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

TEST(Model, LoadsFromAFile) {
  const FredsnetConfig c = tiny_config(Backbone::kResNet50);
  const SafetensorsBuilder b = model_builder(c, 77);
  std::optional<Model> kept;
  {
    const TempFile file(b.build());
    Result<Model> r = Model::load(file.path());
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    EXPECT_EQ(r->source_name(), file.path());
    kept.emplace(std::move(r).value());
  }
  // The mapping outlives the file's name: unlinking does not unmap.
  expect_matches_builder(*kept, b, c);
  kept.reset();
}

TEST(Model, FileErrors) {
  const std::string missing = ::testing::TempDir() + "panonav_no_such_file.safetensors";
  Result<Model> a = Model::load(missing);
  ASSERT_FALSE(a.is_ok());
  EXPECT_EQ(a.status().code(), StatusCode::kNotFound);
  EXPECT_NE(a.status().message().find(missing), std::string::npos);

  Result<Model> d = Model::load(::testing::TempDir());
  ASSERT_FALSE(d.is_ok());
  EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(d.status().message().find("is a folder, expected a regular file"), std::string::npos)
      << d.status().message();

  // A FIFO (issue 18: `mkfifo f; panonav bench f` hung in open()) is refused at once.
  const std::string fifo = ::testing::TempDir() + "panonav_model_fifo";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  Result<Model> f = Model::load(fifo);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  ASSERT_FALSE(f.is_ok());
  EXPECT_NE(f.status().message().find(fifo + ": is a FIFO"), std::string::npos)
      << f.status().message();
  ::unlink(fifo.c_str());
  Result<Model> z = Model::load("/dev/zero");
  ASSERT_FALSE(z.is_ok());
  EXPECT_NE(z.status().message().find("is a character device"), std::string::npos);

  const TempFile empty(std::vector<std::byte>{});
  Result<Model> e = Model::load(empty.path());
  ASSERT_FALSE(e.is_ok());
  EXPECT_EQ(e.status().code(), StatusCode::kDataLoss);
  EXPECT_EQ(e.status().message(), empty.path() +
                                      ": truncated: file has 0 bytes, expected at "
                                      "least 8 (the header length)");

  std::vector<std::byte> full = model_builder(tiny_config(), 3).build();
  full.resize(full.size() - 100);
  const TempFile cut(full);
  Result<Model> t = Model::load(cut.path());
  ASSERT_FALSE(t.is_ok());
  EXPECT_EQ(t.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(t.status().message().find(cut.path() + ": truncated: header says"), std::string::npos);
}

TEST(Model, TruncatedAtSeveralCutPoints) {
  const SafetensorsBuilder b = model_builder(tiny_config(), 11);
  const std::vector<std::byte> full = b.build();
  const std::size_t header_end = 8 + b.header_json().size();
  const std::size_t data_size = full.size() - header_end;
  const std::size_t cuts[] = {3,
                              8,
                              9,
                              header_end / 2,
                              header_end - 1,
                              header_end,
                              header_end + 1,
                              header_end + data_size / 2,
                              full.size() - 1};
  for (std::size_t cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    Result<Model> r = Model::from_bytes({full.data(), cut}, kSource);
    ASSERT_FALSE(r.is_ok());
    EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
    const std::string& msg = r.status().message();
    EXPECT_EQ(msg.rfind(std::string(kSource) + ": truncated: ", 0), 0u) << msg;
    if (cut >= header_end) {
      EXPECT_NE(msg.find("header says " + std::to_string(data_size) + " bytes of data, file has " +
                         std::to_string(cut - header_end)),
                std::string::npos)
          << msg;
    }
  }
}

TEST(Model, CorruptHeader) {
  SafetensorsBuilder b = model_builder(tiny_config(), 12);
  b.raw_header = b.header_json() + "x";
  EXPECT_NE(load_error(b, StatusCode::kDataLoss).find("not valid JSON"), std::string::npos);
  b.raw_header.reset();
  const std::size_t after_length = b.build().size() - 8;
  b.header_length = after_length + 1;
  EXPECT_NE(load_error(b, StatusCode::kDataLoss)
                .find("truncated: header length says " + std::to_string(after_length + 1) +
                      " bytes of header, file has " + std::to_string(after_length)),
            std::string::npos);
  b.header_length = std::uint64_t{200} << 20;
  EXPECT_NE(load_error(b, StatusCode::kDataLoss).find("exceeds the limit of 104857600"),
            std::string::npos);
}

TEST(Model, OverlappingTensors) {
  SafetensorsBuilder b = model_builder(tiny_config(), 13);
  const std::string a = b.tensors()[0].name, c = b.tensors()[1].name;
  // The second tensor claims the first tensor's bytes; both have 8*3*7*7*4 and 8*4 bytes.
  b.raw_offsets[c] = "[0, 32]";
  const std::string msg = load_error(b, StatusCode::kDataLoss);
  EXPECT_NE(msg.find("'" + a + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'" + c + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("overlap"), std::string::npos) << msg;
}

TEST(Model, MissingTensor) {
  SafetensorsBuilder b = model_builder(tiny_config(), 14);
  const std::string name = "Encoder.FB2.block.0.conv_gg.midConv.1.running_var";
  ASSERT_TRUE(b.remove(name));
  EXPECT_EQ(load_error(b, StatusCode::kNotFound),
            std::string(kSource) + ": missing tensor '" + name + "'");
  // Several missing: the first in forward order is named with a count of the rest.
  ASSERT_TRUE(b.remove("DepthEstimator.outDepthConv.Conv.bias"));
  ASSERT_TRUE(b.remove("Decoder.alpha3"));
  ASSERT_TRUE(b.remove("feature_extractor.encoder.layer3.1.bn2.bias"));
  EXPECT_EQ(load_error(b, StatusCode::kNotFound),
            std::string(kSource) +
                ": missing tensor 'feature_extractor.encoder.layer3.1.bn2.bias' (and 3 more)");
}

TEST(Model, ExtraTensor) {
  SafetensorsBuilder b = model_builder(tiny_config(), 15);
  std::mt19937 rng(1);
  // A name the authors' checkpoint has but converters must drop.
  b.add_f32("SemanticSegmentator.alphas.0", {1}, rng);
  EXPECT_EQ(load_error(b, StatusCode::kInvalidArgument),
            std::string(kSource) + ": unexpected tensor 'SemanticSegmentator.alphas.0'");
  b.add_f32("Encoder.FB1.block.0.AF1.weight", {4}, rng);
  EXPECT_NE(load_error(b, StatusCode::kInvalidArgument).find("(and 1 more)"), std::string::npos);
}

TEST(Model, WrongShape) {
  SafetensorsBuilder b = model_builder(tiny_config(), 16);
  testing::BuiltTensor* t = b.find("Encoder.FB1.block.0.conv_ll.weight");
  ASSERT_NE(t, nullptr);
  // Same byte count (4*4*3*3 = 144 = 16*9), different shape.
  t->shape = {16, 9, 1, 1};
  EXPECT_EQ(load_error(b, StatusCode::kInvalidArgument),
            std::string(kSource) +
                ": tensor 'Encoder.FB1.block.0.conv_ll.weight' has shape [16,9,1,1], expected "
                "[4,4,3,3]");
  t->shape = {4, 4, 9};
  EXPECT_NE(load_error(b, StatusCode::kInvalidArgument).find("[4,4,9], expected [4,4,3,3]"),
            std::string::npos);
}

TEST(Model, WrongDtype) {
  SafetensorsBuilder b = model_builder(tiny_config(), 17);
  testing::BuiltTensor* t = b.find("Decoder.alpha2");
  ASSERT_NE(t, nullptr);
  t->dtype = "I32";  // same four bytes
  EXPECT_EQ(load_error(b, StatusCode::kUnsupported),
            std::string(kSource) + ": tensor 'Decoder.alpha2' has dtype I32, expected F32");
  t->dtype = "F16";
  t->data.resize(2);
  EXPECT_NE(load_error(b, StatusCode::kUnsupported).find("dtype F16, expected F32"),
            std::string::npos);
}

TEST(Model, MissingMetadata) {
  SafetensorsBuilder b = model_builder(tiny_config(), 18);
  b.raw_metadata = R"({"format": "pt"})";
  EXPECT_NE(load_error(b, StatusCode::kNotFound).find("no key 'panonav'"), std::string::npos);
  SafetensorsBuilder none;
  std::mt19937 rng(2);
  for (const TensorSpec& s : expected_tensors(tiny_config())) none.add_f32(s.name, s.shape, rng);
  EXPECT_NE(load_error(none, StatusCode::kNotFound).find("no '__metadata__'"), std::string::npos);
}

TEST(Model, OtherMetadataKeysAreAllowed) {
  SafetensorsBuilder b = model_builder(tiny_config(), 19);
  b.metadata("format", "pt").metadata("trained_on", "Stanford2D3D");
  std::vector<std::byte> storage;
  EXPECT_TRUE(load_built(b, storage).is_ok());
}

TEST(Model, ConfigErrorsNameTheKey) {
  const FredsnetConfig c = tiny_config();
  struct Case {
    const char* key;
    const char* value;
    StatusCode code;
  } cases[] = {
      {"backbone", "\"vgg16\"", StatusCode::kInvalidArgument},
      {"head_width", "15", StatusCode::kInvalidArgument},
      {"input_w", "100", StatusCode::kInvalidArgument},
      {"version", "7", StatusCode::kUnsupported},
      {"colour_map", "[]", StatusCode::kInvalidArgument},
  };
  for (const Case& k : cases) {
    const std::string config = ConfigJson(c).set(k.key, k.value).str();
    const std::string msg = load_error(model_builder(c, 20, config), k.code);
    EXPECT_NE(msg.find(std::string(kSource) + ": metadata 'panonav': config"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find(std::string("'") + k.key + "'"), std::string::npos) << msg;
  }
  const std::string msg =
      load_error(model_builder(c, 21, "{not json"), StatusCode::kInvalidArgument);
  EXPECT_NE(msg.find("config is not valid JSON: at byte 1"), std::string::npos) << msg;
}

// The configuration decides the list: weights for one variant are refused under another's
// configuration, by name.
TEST(Model, ConfigurationMismatch) {
  const FredsnetConfig r18 = tiny_config(Backbone::kResNet18);
  FredsnetConfig r34 = r18;
  r34.backbone = Backbone::kResNet34;
  const std::string msg =
      load_error(model_builder(r18, 22, ConfigJson(r34).str()), StatusCode::kNotFound);
  EXPECT_NE(msg.find("missing tensor 'feature_extractor.encoder.layer1.2.conv1.weight'"),
            std::string::npos)
      << msg;

  FredsnetConfig wider = r18;
  wider.head_width = 20;
  const std::string shape_msg =
      load_error(model_builder(r18, 23, ConfigJson(wider).str()), StatusCode::kInvalidArgument);
  EXPECT_NE(shape_msg.find("'SemanticSegmentator.ScaleMediator.0.0.layer1.4.Conv.weight' has shape "
                           "[16,8,1,1], expected [20,8,1,1]"),
            std::string::npos)
      << shape_msg;
}

}  // namespace
}  // namespace panonav

namespace panonav {
namespace {

void put_f32(testing::BuiltTensor* t, std::size_t i, float v) {
  std::memcpy(t->data.data() + 4 * i, &v, 4);
}

TEST(Model, NonFiniteWeightsAreRefusedNamingTheTensor) {
  for (const float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
        -std::numeric_limits<float>::infinity()}) {
    SafetensorsBuilder b = model_builder(tiny_config(), 21);
    testing::BuiltTensor* t = b.find("Decoder.FB2.block.0.conv_lg.weight");
    ASSERT_NE(t, nullptr);
    put_f32(t, 7, bad);
    const std::string msg = load_error(b, StatusCode::kInvalidArgument);
    EXPECT_NE(msg.find("tensor 'Decoder.FB2.block.0.conv_lg.weight' holds " +
                       std::string(std::isnan(bad) ? "NaN" : "an infinity") + " at element 7"),
              std::string::npos)
        << msg;
  }
}

TEST(Model, AnInt8WeightOfMinus128IsRefused) {
  const std::string path = std::string(PANONAV_FIXTURE_DIR) + "/int8/demo-lite-int8.safetensors";
  auto good = Model::load(path);
  ASSERT_TRUE(good.is_ok()) << good.status().to_string();
  const TensorInfo* q = good->find("Encoder.FB1.block.0.conv_lg.qweight");
  ASSERT_NE(q, nullptr);
  ASSERT_EQ(q->dtype, DType::kI8);
  // The same file with one weight byte changed to 0x80.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::vector<std::byte> bytes;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) bytes.push_back(std::byte(c));
  std::fclose(f);
  Result<Model> mapped = Model::from_bytes(bytes, "copy");
  ASSERT_TRUE(mapped.is_ok());
  const std::size_t at =
      static_cast<std::size_t>(mapped->find(q->name)->data.data() - bytes.data()) + 3;
  bytes[at] = std::byte{0x80};
  Result<Model> r = Model::from_bytes(bytes, "copy");
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("tensor 'Encoder.FB1.block.0.conv_lg.qweight' holds -128 "
                                      "at element 3"),
            std::string::npos)
      << r.status().message();
}

TEST(Model, ARemovedTensorIsNotCalledTrailingBytes) {
  SafetensorsBuilder b = model_builder(tiny_config(), 22);
  // The header loses the last tensor's entry but the file keeps its bytes.
  b.trailing_bytes = b.tensors().back().data.size();
  const std::string gone = b.tensors().back().name;
  b.tensors().pop_back();
  const std::string msg = load_error(b, StatusCode::kDataLoss);
  EXPECT_NE(msg.find("belong to no tensor (was a tensor removed from the header"),
            std::string::npos)
      << msg;
}

}  // namespace
}  // namespace panonav
