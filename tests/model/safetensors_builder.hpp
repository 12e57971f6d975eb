// SPDX-License-Identifier: Apache-2.0
// Test-side writer of safetensors files, independent of the reader under test: it lays out
// the bytes itself and has knobs to corrupt every part of the container, so each reader
// check can be driven from a file that differs from a valid one in exactly one way.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "panonav/model.hpp"

namespace panonav::testing {

// Strings here are built by appending: `"," + std::string(...)` trips a false -Wrestrict
// positive in GCC 12.

// `s` as a JSON string literal.
inline std::string json_quote(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(ch);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out.push_back(ch);
    }
  }
  return out + "\"";
}

inline std::string json_int_array(const std::vector<std::int64_t>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ",";
    s += std::to_string(v[i]);
  }
  return s + "]";
}

// The configuration document as an ordered list of (key, raw JSON value), so a test can
// replace, add or remove one key and leave the rest valid.
class ConfigJson {
 public:
  explicit ConfigJson(const FredsnetConfig& c) {
    const char* bb = c.backbone == Backbone::kResNet18   ? "resnet18"
                     : c.backbone == Backbone::kResNet34 ? "resnet34"
                                                         : "resnet50";
    set("format", "\"panonav.fredsnet\"");
    set("version", "2");
    set("precision", json_quote(precision_name(c.precision)));
    set("backbone", json_quote(bb));
    set("stem_width", std::to_string(c.stem_width));
    set("stage_planes", ints(c.stage_planes.begin(), c.stage_planes.end()));
    set("latent", std::to_string(c.latent));
    set("decoder_tail", ints(c.decoder_tail.begin(), c.decoder_tail.end()));
    set("head_width", std::to_string(c.head_width));
    set("num_classes", std::to_string(c.num_classes));
    set("input_h", std::to_string(c.input_h));
    set("input_w", std::to_string(c.input_w));
    set("mean", floats(c.mean));
    set("std", floats(c.std));
    std::string names = "[";
    for (std::size_t i = 0; i < c.class_names.size(); ++i) {
      if (i) names += ",";
      names += json_quote(c.class_names[i]);
    }
    set("class_names", names + "]");
  }

  ConfigJson& set(const std::string& key, const std::string& raw) {
    for (auto& [k, v] : fields_) {
      if (k == key) {
        v = raw;
        return *this;
      }
    }
    fields_.emplace_back(key, raw);
    return *this;
  }

  ConfigJson& erase(const std::string& key) {
    for (auto it = fields_.begin(); it != fields_.end(); ++it) {
      if (it->first == key) {
        fields_.erase(it);
        break;
      }
    }
    return *this;
  }

  std::string str() const {
    std::string s = "{";
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      if (i) s += ", ";
      s += json_quote(fields_[i].first);
      s += ": ";
      s += fields_[i].second;
    }
    return s + "}";
  }

 private:
  template <typename It>
  static std::string ints(It b, It e) {
    std::string s = "[";
    for (It it = b; it != e; ++it) {
      if (it != b) s += ",";
      s += std::to_string(*it);
    }
    return s + "]";
  }

  static std::string floats(const std::array<float, 3>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < 3; ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v[i]));
      if (i) s += ",";
      s += buf;
    }
    return s + "]";
  }

  std::vector<std::pair<std::string, std::string>> fields_;
};

struct BuiltTensor {
  std::string name;
  std::string dtype = "F32";
  std::vector<std::int64_t> shape;
  std::vector<std::byte> data;
};

inline std::size_t test_dtype_size(const std::string& dtype) {
  if (dtype == "F64" || dtype == "I64") return 8;
  if (dtype == "F32" || dtype == "I32") return 4;
  if (dtype == "F16" || dtype == "BF16" || dtype == "I16") return 2;
  return 1;
}

inline std::vector<std::byte> random_bytes(std::size_t n, std::mt19937& rng) {
  std::vector<std::byte> out(n);
  for (auto& b : out) b = static_cast<std::byte>(rng() & 0xFF);
  return out;
}

inline std::vector<std::byte> random_f32(std::int64_t count, std::mt19937& rng) {
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<std::byte> out(static_cast<std::size_t>(count) * 4);
  for (std::int64_t i = 0; i < count; ++i) {
    const float f = dist(rng);
    std::memcpy(out.data() + i * 4, &f, 4);
  }
  return out;
}

class SafetensorsBuilder {
 public:
  // Tensors are laid out back to back in the order added.
  SafetensorsBuilder& add(BuiltTensor t) {
    tensors_.push_back(std::move(t));
    return *this;
  }
  SafetensorsBuilder& add_f32(const std::string& name, std::vector<std::int64_t> shape,
                              std::mt19937& rng) {
    std::int64_t n = 1;
    for (std::int64_t d : shape) n *= d;
    return add({name, "F32", std::move(shape), random_f32(n, rng)});
  }
  SafetensorsBuilder& metadata(const std::string& key, const std::string& value) {
    metadata_.emplace_back(key, json_quote(value));
    return *this;
  }

  std::vector<BuiltTensor>& tensors() { return tensors_; }
  const std::vector<BuiltTensor>& tensors() const { return tensors_; }
  BuiltTensor* find(const std::string& name) {
    for (auto& t : tensors_) {
      if (t.name == name) return &t;
    }
    return nullptr;
  }
  bool remove(const std::string& name) {
    for (auto it = tensors_.begin(); it != tensors_.end(); ++it) {
      if (it->name == name) {
        tensors_.erase(it);
        return true;
      }
    }
    return false;
  }

  // Corruption knobs. Each replaces one computed part of the file with the given raw text.
  std::optional<std::string> raw_header;           // the whole JSON header
  std::optional<std::string> raw_metadata;         // the "__metadata__" value
  std::optional<std::uint64_t> header_length;      // the 8-byte length prefix
  std::map<std::string, std::string> raw_offsets;  // "data_offsets" value per tensor
  std::map<std::string, std::string> raw_shape;    // "shape" value per tensor
  std::map<std::string, std::string> extra_field;  // extra raw `"k": v` per tensor
  std::size_t trailing_bytes = 0;                  // appended after the data

  std::string header_json() const {
    if (raw_header) return *raw_header;
    std::string h = "{";
    bool first = true;
    if (raw_metadata || !metadata_.empty()) {
      h += "\"__metadata__\":";
      if (raw_metadata) {
        h += *raw_metadata;
      } else {
        h += "{";
        for (std::size_t i = 0; i < metadata_.size(); ++i) {
          if (i) h += ",";
          h += json_quote(metadata_[i].first);
          h += ":";
          h += metadata_[i].second;
        }
        h += "}";
      }
      first = false;
    }
    std::size_t offset = 0;
    for (const BuiltTensor& t : tensors_) {
      const std::size_t end = offset + t.data.size();
      h += first ? "" : ",";
      first = false;
      h += json_quote(t.name) + ":{\"dtype\":" + json_quote(t.dtype) + ",\"shape\":";
      h += lookup(raw_shape, t.name).value_or(json_int_array(t.shape));
      h += ",\"data_offsets\":";
      h += lookup(raw_offsets, t.name)
               .value_or("[" + std::to_string(offset) + "," + std::to_string(end) + "]");
      if (auto extra = lookup(extra_field, t.name)) h += "," + *extra;
      h += "}";
      offset = end;
    }
    return h + "}";
  }

  std::vector<std::byte> build() const {
    const std::string header = header_json();
    const std::uint64_t n = header_length.value_or(header.size());
    std::vector<std::byte> out;
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((n >> (8 * i)) & 0xFF));
    for (char c : header) out.push_back(static_cast<std::byte>(c));
    for (const BuiltTensor& t : tensors_) out.insert(out.end(), t.data.begin(), t.data.end());
    out.insert(out.end(), trailing_bytes, std::byte{0x5A});
    return out;
  }

 private:
  static std::optional<std::string> lookup(const std::map<std::string, std::string>& m,
                                           const std::string& k) {
    auto it = m.find(k);
    if (it == m.end()) return std::nullopt;
    return it->second;
  }

  std::vector<BuiltTensor> tensors_;
  std::vector<std::pair<std::string, std::string>> metadata_;  // key, raw JSON value
};

// A valid model file for `c`: every expected tensor with random F32 data, and the
// configuration under "panonav" (or `config_json` instead, when given).
inline SafetensorsBuilder model_builder(const FredsnetConfig& c, std::uint32_t seed,
                                        std::optional<std::string> config_json = {}) {
  std::mt19937 rng(seed);
  SafetensorsBuilder b;
  b.metadata("panonav", config_json.value_or(ConfigJson(c).str()));
  for (const TensorSpec& s : expected_tensors(c)) b.add_f32(s.name, s.shape, rng);
  return b;
}

inline std::vector<std::string> class_names(int n) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("class" + std::to_string(i));
  return names;
}

// The small configuration the tests run on: every rule satisfied, every path exercised
// (layer1 of ResNet-18/34 needs no downsample here; ResNet-50 widths are made smaller).
inline FredsnetConfig tiny_config(Backbone backbone = Backbone::kResNet18) {
  FredsnetConfig c;
  c.backbone = backbone;
  c.stem_width = 8;
  c.stage_planes = backbone == Backbone::kResNet50 ? std::array<int, 4>{4, 8, 16, 32}
                                                   : std::array<int, 4>{8, 16, 32, 64};
  c.latent = 32;
  c.decoder_tail = {16, 8};
  c.head_width = 16;
  c.num_classes = 14;
  c.input_h = 64;
  c.input_w = 128;
  c.mean = {0.485f, 0.456f, 0.406f};
  c.std = {0.229f, 0.224f, 0.225f};
  c.class_names = class_names(14);
  return c;
}

inline std::span<const std::byte> as_span(const std::vector<std::byte>& v) {
  return {v.data(), v.size()};
}

}  // namespace panonav::testing
