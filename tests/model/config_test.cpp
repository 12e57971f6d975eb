// SPDX-License-Identifier: Apache-2.0
// parse_fredsnet_config against the rules of docs/MODEL_FORMAT.md, one violation at a time.
#include <gtest/gtest.h>

#include <string>

#include "model/safetensors_builder.hpp"
#include "panonav/model.hpp"

namespace panonav {
namespace {

using testing::ConfigJson;

// The example document of MODEL_FORMAT.md, verbatim.
constexpr const char* kPublished = R"({
  "format": "panonav.fredsnet", "version": 2, "precision": "fp32",
  "backbone": "resnet50", "stem_width": 64, "stage_planes": [64, 128, 256, 512],
  "latent": 1024, "decoder_tail": [64, 16], "head_width": 128,
  "num_classes": 14, "input_h": 256, "input_w": 512,
  "mean": [0.485, 0.456, 0.406], "std": [0.229, 0.224, 0.225],
  "class_names": ["<UNK>", "beam", "board", "bookcase", "ceiling", "chair", "clutter",
                  "column", "door", "floor", "sofa", "table", "wall", "window"]
})";

TEST(FredsnetConfig, ParsesThePublishedDocument) {
  Result<FredsnetConfig> r = parse_fredsnet_config(kPublished);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  const FredsnetConfig& c = *r;
  EXPECT_EQ(c.backbone, Backbone::kResNet50);
  EXPECT_EQ(c.stem_width, 64);
  EXPECT_EQ(c.stage_planes, (std::array<int, 4>{64, 128, 256, 512}));
  EXPECT_EQ(c.latent, 1024);
  EXPECT_EQ(c.decoder_tail, (std::array<int, 2>{64, 16}));
  EXPECT_EQ(c.head_width, 128);
  EXPECT_EQ(c.num_classes, 14);
  EXPECT_EQ(c.input_h, 256);
  EXPECT_EQ(c.input_w, 512);
  EXPECT_EQ(c.mean, (std::array<float, 3>{0.485f, 0.456f, 0.406f}));
  EXPECT_EQ(c.std, (std::array<float, 3>{0.229f, 0.224f, 0.225f}));
  ASSERT_EQ(c.class_names.size(), 14u);
  EXPECT_EQ(c.class_names.front(), "<UNK>");
  EXPECT_EQ(c.class_names[9], "floor");
  EXPECT_EQ(c.class_names.back(), "window");
  EXPECT_EQ(c.precision, Precision::kFp32);
  EXPECT_EQ(c.feature_width(0), 256);
  EXPECT_EQ(c.feature_width(3), 2048);
}

TEST(FredsnetConfig, RoundTripsEveryBackbone) {
  const std::pair<Backbone, int> cases[] = {
      {Backbone::kResNet18, 1}, {Backbone::kResNet34, 1}, {Backbone::kResNet50, 4}};
  for (const auto& [bb, expansion] : cases) {
    FredsnetConfig in = testing::tiny_config(bb);
    in.mean = {0.1f, -0.25f, 3.0f};
    Result<FredsnetConfig> r = parse_fredsnet_config(ConfigJson(in).str());
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    EXPECT_EQ(r->backbone, bb);
    EXPECT_EQ(r->expansion(), expansion);
    EXPECT_EQ(r->stage_planes, in.stage_planes);
    EXPECT_EQ(r->mean, in.mean);
    EXPECT_EQ(r->class_names, in.class_names);
  }
}

struct Violation {
  const char* key;    // the key to edit
  const char* value;  // its new raw JSON value, or nullptr to remove it
  StatusCode code;
  const char* named;  // what the message must name
};

class ConfigRule : public ::testing::TestWithParam<Violation> {};

TEST_P(ConfigRule, IsEnforcedAndNamed) {
  const Violation& v = GetParam();
  ConfigJson doc(testing::tiny_config());
  if (v.value) {
    doc.set(v.key, v.value);
  } else {
    doc.erase(v.key);
  }
  Result<FredsnetConfig> r = parse_fredsnet_config(doc.str());
  ASSERT_FALSE(r.is_ok()) << doc.str();
  EXPECT_EQ(r.status().code(), v.code) << r.status().to_string();
  EXPECT_NE(r.status().message().find(v.named), std::string::npos) << r.status().message();
}

constexpr StatusCode kInvalid = StatusCode::kInvalidArgument;

const Violation kViolations[] = {
    {"format", "\"panonav.other\"", kInvalid, "'format'"},
    {"format", "1", kInvalid, "'format'"},
    {"version", "3", StatusCode::kUnsupported, "'version'"},
    // Version 1 named the mediators without the authors' ".0."; the error says how to upgrade.
    {"version", "1", StatusCode::kUnsupported, "tools/upgrade_model.py"},
    {"version", "1.0", kInvalid, "'version'"},
    {"version", "\"2\"", kInvalid, "'version'"},
    {"precision", "\"int16\"", StatusCode::kUnsupported, "'precision'"},
    // int8 is a precision, but needs its quantisation document (tests/nn/int8_engine_test.cpp).
    {"precision", "\"int8\"", kInvalid, "'quantisation'"},
    {"precision", "null", kInvalid, "'precision'"},
    {"backbone", "\"resnet101\"", kInvalid, "'backbone'"},
    {"backbone", "\"ResNet50\"", kInvalid, "'backbone'"},
    {"stem_width", "6", kInvalid, "'stem_width'"},
    {"stem_width", "0", kInvalid, "'stem_width'"},
    {"stem_width", "-8", kInvalid, "'stem_width'"},
    {"stem_width", "8.0", kInvalid, "'stem_width'"},
    {"stem_width", "\"8\"", kInvalid, "'stem_width'"},
    {"stem_width", "4294967296", kInvalid, "'stem_width'"},
    {"stage_planes", "[8, 16, 30, 64]", kInvalid, "'stage_planes[2]'"},
    {"stage_planes", "[8, 16, 32]", kInvalid, "'stage_planes'"},
    {"stage_planes", "[8, 16, 32, 64, 128]", kInvalid, "'stage_planes'"},
    {"stage_planes", "8", kInvalid, "'stage_planes'"},
    {"stage_planes", "[0, 16, 32, 64]", kInvalid, "'stage_planes[0]'"},
    {"latent", "0", kInvalid, "'latent'"},
    {"latent", "34", kInvalid, "'latent'"},
    {"decoder_tail", "[16, -4]", kInvalid, "'decoder_tail[1]'"},
    {"decoder_tail", "[16]", kInvalid, "'decoder_tail'"},
    {"head_width", "18", kInvalid, "'head_width'"},
    {"head_width", "1e2", kInvalid, "'head_width'"},
    {"num_classes", "0", kInvalid, "'num_classes'"},
    {"num_classes", "256", kInvalid, "'num_classes'"},
    {"num_classes", "13", kInvalid, "'class_names': expected 13 entries (num_classes), found 14"},
    {"class_names", "[\"a\", \"b\"]", kInvalid, "'class_names'"},
    {"class_names",
     "[\"a\", \"b\", \"c\", \"d\", \"e\", \"f\", \"g\", \"h\", \"i\", \"j\", "
     "\"k\", \"l\", \"m\", 14]",
     kInvalid, "'class_names[13]'"},
    {"class_names", "\"floor\"", kInvalid, "'class_names'"},
    {"input_h", "100", kInvalid, "'input_h'"},
    {"input_h", "0", kInvalid, "'input_h'"},
    {"input_h", "48", kInvalid, "'input_h'"},
    {"input_w", "-128", kInvalid, "'input_w'"},
    {"input_w", "130", kInvalid, "'input_w'"},
    {"input_w", "32768", kInvalid, "'input_w'"},
    {"mean", "[0.5, 0.5]", kInvalid, "'mean'"},
    {"mean", "[0.5, \"x\", 0.5]", kInvalid, "'mean[1]'"},
    {"mean", "[0.5, 0.5, 1e39]", kInvalid, "'mean[2]'"},
    {"std", "[0.2, 0.0, 0.2]", kInvalid, "'std[1]'"},
    {"std", "[0.2, 0.2, -0.1]", kInvalid, "'std[2]'"},
    {"std", "[1e-50, 0.2, 0.2]", kInvalid, "'std[0]'"},  // positive, but 0 as a float
    {"std", "[0.2, 0.2, 0.2, 0.2]", kInvalid, "'std'"},
    {"dropout", "0.1", kInvalid, "unknown key 'dropout'"},
    {"Backbone", "\"resnet18\"", kInvalid, "unknown key 'Backbone'"},
};

INSTANTIATE_TEST_SUITE_P(Rules, ConfigRule, ::testing::ValuesIn(kViolations));

class MissingKey : public ::testing::TestWithParam<const char*> {};

TEST_P(MissingKey, IsRejectedByName) {
  ConfigJson doc(testing::tiny_config());
  doc.erase(GetParam());
  Result<FredsnetConfig> r = parse_fredsnet_config(doc.str());
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message(), std::string("config: missing key '") + GetParam() + "'");
}

INSTANTIATE_TEST_SUITE_P(EveryKey, MissingKey,
                         ::testing::Values("format", "version", "precision", "backbone",
                                           "stem_width", "stage_planes", "latent", "decoder_tail",
                                           "head_width", "num_classes", "input_h", "input_w",
                                           "mean", "std", "class_names"));

TEST(FredsnetConfig, LimitsAreInclusive) {
  ConfigJson doc(testing::tiny_config());
  doc.set("num_classes", "1").set("class_names", "[\"floor\"]");
  doc.set("input_h", "32").set("input_w", "16384").set("head_width", "65536");
  doc.set("std", "[1e-30, 0.5, 3e38]");
  Result<FredsnetConfig> r = parse_fredsnet_config(doc.str());
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ(r->num_classes, 1);
  EXPECT_EQ(r->input_w, 16384);
  EXPECT_EQ(r->head_width, 65536);
  EXPECT_GT(r->std[0], 0.0f);
}

TEST(FredsnetConfig, NotAnObjectOrNotJson) {
  Result<FredsnetConfig> a = parse_fredsnet_config("[1]");
  ASSERT_FALSE(a.is_ok());
  EXPECT_EQ(a.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(a.status().message().find("expected a JSON object"), std::string::npos);
  Result<FredsnetConfig> b = parse_fredsnet_config(R"({"format": "panonav.fredsnet",})");
  ASSERT_FALSE(b.is_ok());
  EXPECT_EQ(b.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(b.status().message().find("not valid JSON: at byte 30"), std::string::npos)
      << b.status().message();
  ConfigJson dup(testing::tiny_config());
  Result<FredsnetConfig> c = parse_fredsnet_config(dup.str() + " ");
  ASSERT_TRUE(c.is_ok());
  std::string twice = dup.str();
  twice.insert(1, "\"latent\": 32, ");
  Result<FredsnetConfig> d = parse_fredsnet_config(twice);
  ASSERT_FALSE(d.is_ok());
  EXPECT_NE(d.status().message().find("duplicate key \"latent\""), std::string::npos);
}

}  // namespace
}  // namespace panonav
