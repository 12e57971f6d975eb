// SPDX-License-Identifier: Apache-2.0
// The architecture configuration stored under the "panonav" metadata key (MODEL_FORMAT.md).
// Every key is required and checked: a silent default here would build a different network
// from the one the weights were trained for.
#include <array>
#include <cfloat>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "model/json.hpp"
#include "panonav/model.hpp"

namespace panonav {
namespace {

constexpr std::string_view kFormat = "panonav.fredsnet";
// Version 2: the head mediators carry the authors' exact names (ScaleMediator.<i>.0.layer1.*).
constexpr std::int64_t kVersion = 2;

constexpr std::array<std::string_view, 15> kKeys = {
    "format",       "version", "precision",    "backbone",   "stem_width",
    "stage_planes", "latent",  "decoder_tail", "head_width", "num_classes",
    "input_h",      "input_w", "mean",         "std",        "class_names"};

std::string found(const json::Value& v) {
  if (v.is_number()) return v.text();
  if (v.is_string()) return "\"" + v.text() + "\"";
  return json::kind_name(v.kind());
}

class ConfigReader {
 public:
  explicit ConfigReader(const json::Value& root) : root_(root) {}

  Status check_keys() const {
    for (const json::Member& m : root_.members()) {
      bool known = m.key == "quantisation";  // int8 files; checked with the precision
      for (std::string_view k : kKeys) known = known || m.key == k;
      if (!known) return invalid_argument("config: unknown key '" + m.key + "'");
    }
    for (std::string_view k : kKeys) {
      if (root_.find(k) == nullptr) {
        return invalid_argument("config: missing key '" + std::string(k) + "'");
      }
    }
    return Status::ok();
  }

  const json::Value& at(std::string_view key) const { return *root_.find(key); }

  static Status bad(const std::string& key, const std::string& expected, const json::Value& v) {
    return invalid_argument("config key '" + key + "': expected " + expected + ", found " +
                            found(v));
  }

  static Result<std::string> string_value(const std::string& key, const json::Value& v) {
    if (!v.is_string()) return bad(key, "a string", v);
    return v.text();
  }

  static Result<int> int_value(const std::string& key, const json::Value& v, int lo, int hi,
                               const std::string& expected) {
    const std::optional<std::int64_t> n = v.as_int64();
    if (!n || *n < lo || *n > hi) return bad(key, expected, v);
    return static_cast<int>(*n);
  }

  static Result<int> width_value(const std::string& key, const json::Value& v) {
    PANONAV_ASSIGN_OR_RETURN(int w, int_value(key, v, 1, kMaxWidth, kWidthRule));
    if (w % 4 != 0) return bad(key, kWidthRule, v);
    return w;
  }

  static Result<int> size_value(const std::string& key, const json::Value& v) {
    PANONAV_ASSIGN_OR_RETURN(int s, int_value(key, v, 1, kMaxInputSize, kSizeRule));
    if (s % 32 != 0) return bad(key, kSizeRule, v);
    return s;
  }

  // `why` says where the expected length comes from, when it is not fixed by the format.
  static Status array_of(const std::string& key, const json::Value& v, std::size_t n,
                         const std::string& why = "") {
    if (!v.is_array()) return bad(key, "an array of " + std::to_string(n), v);
    if (v.items().size() != n) {
      return invalid_argument("config key '" + key + "': expected " + std::to_string(n) +
                              " entries" + why + ", found " + std::to_string(v.items().size()));
    }
    return Status::ok();
  }

  template <std::size_t N>
  Result<std::array<int, N>> widths(const std::string& key) const {
    const json::Value& v = at(key);
    PANONAV_RETURN_IF_ERROR(array_of(key, v, N));
    std::array<int, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      PANONAV_ASSIGN_OR_RETURN(out[i], width_value(indexed(key, i), v.items()[i]));
    }
    return out;
  }

  Result<std::array<float, 3>> floats3(const std::string& key, bool positive) const {
    const json::Value& v = at(key);
    PANONAV_RETURN_IF_ERROR(array_of(key, v, 3));
    std::array<float, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      const json::Value& x = v.items()[i];
      const std::string expected = positive ? "a positive number" : "a finite number";
      if (!x.is_number() || std::fabs(x.as_double()) > FLT_MAX) {
        return bad(indexed(key, i), expected, x);
      }
      out[i] = static_cast<float>(x.as_double());
      // Checked after rounding: 1e-50 is positive as a double but 0 as a float.
      if (positive && !(out[i] > 0.0f)) return bad(indexed(key, i), expected, x);
    }
    return out;
  }

  static std::string indexed(const std::string& key, std::size_t i) {
    return key + "[" + std::to_string(i) + "]";
  }

  static constexpr int kMaxWidth = 65536;
  static constexpr int kMaxInputSize = 16384;
  static constexpr const char* kWidthRule = "a positive multiple of 4 (at most 65536)";
  static constexpr const char* kSizeRule = "a positive multiple of 32 (at most 16384)";

 private:
  const json::Value& root_;
};

// The "quantisation" document of an int8 file (docs/MODEL_FORMAT.md, "int8 models").
Result<QuantisationConfig> parse_quantisation(const json::Value& q) {
  if (!q.is_object()) return ConfigReader::bad("quantisation", "an object", q);
  for (const json::Member& m : q.members()) {
    if (m.key != "scheme" && m.key != "version" && m.key != "spectral" && m.key != "activations" &&
        m.key != "depth_head") {
      return invalid_argument("config key 'quantisation': unknown key '" + m.key + "'");
    }
  }
  for (const char* k : {"scheme", "version", "spectral", "activations"}) {
    if (q.find(k) == nullptr) {
      return invalid_argument(std::string("config key 'quantisation': missing key '") + k + "'");
    }
  }
  const json::Value& scheme = *q.find("scheme");
  if (!scheme.is_string() || scheme.text() != "panonav.int8") {
    return ConfigReader::bad("quantisation.scheme", "\"panonav.int8\"", scheme);
  }
  const json::Value& version = *q.find("version");
  if (version.as_int64() != std::optional<std::int64_t>(1)) {
    return unsupported("config key 'quantisation.version': this reader knows version 1, found " +
                       found(version));
  }
  QuantisationConfig out;
  const json::Value& spectral = *q.find("spectral");
  if (!spectral.is_string() || (spectral.text() != "float" && spectral.text() != "int")) {
    return ConfigReader::bad("quantisation.spectral", "\"float\" or \"int\"", spectral);
  }
  out.spectral = spectral.text() == "int" ? SpectralPrecision::kInt : SpectralPrecision::kFloat;
  if (const json::Value* dh = q.find("depth_head")) {  // optional, default "int8"
    if (!dh->is_string() || (dh->text() != "int8" && dh->text() != "float")) {
      return ConfigReader::bad("quantisation.depth_head", "\"int8\" or \"float\"", *dh);
    }
    out.depth_head = dh->text() == "float" ? DepthHeadPrecision::kFloat : DepthHeadPrecision::kInt8;
  }
  const json::Value& acts = *q.find("activations");
  if (!acts.is_object()) return ConfigReader::bad("quantisation.activations", "an object", acts);
  for (const json::Member& m : acts.members()) {
    const std::string key = "quantisation.activations." + m.key;
    const json::Value& a = m.value;
    if (!a.is_object() || a.members().size() != 2 || a.find("scale") == nullptr ||
        a.find("zero_point") == nullptr) {
      return ConfigReader::bad(key, "an object with exactly 'scale' and 'zero_point'", a);
    }
    const json::Value& sv = *a.find("scale");
    ActivationQuant aq;
    aq.name = m.key;
    // A positive, finite float32: checked after rounding (1e-50 is 0 as a float).
    if (!sv.is_number() || std::fabs(sv.as_double()) > FLT_MAX) {
      return ConfigReader::bad(key + ".scale", "a positive finite float32", sv);
    }
    aq.scale = static_cast<float>(sv.as_double());
    if (!(aq.scale > 0.0f) || !std::isfinite(aq.scale)) {
      return ConfigReader::bad(key + ".scale", "a positive finite float32", sv);
    }
    PANONAV_ASSIGN_OR_RETURN(
        aq.zero_point, ConfigReader::int_value(key + ".zero_point", *a.find("zero_point"), -128,
                                               127, "an integer in [-128, 127]"));
    out.activations.push_back(std::move(aq));
  }
  return out;
}

}  // namespace

const char* precision_name(Precision precision) {
  return precision == Precision::kInt8 ? "int8" : "fp32";
}
const char* precision_name(SpectralPrecision precision) {
  return precision == SpectralPrecision::kInt ? "int" : "float";
}
const char* precision_name(DepthHeadPrecision precision) {
  return precision == DepthHeadPrecision::kFloat ? "float" : "int8";
}

Result<FredsnetConfig> parse_fredsnet_config(std::string_view text) {
  Result<json::Value> parsed = json::parse(text);
  if (!parsed.is_ok())
    return invalid_argument("config is not valid JSON: " + parsed.status().message());
  const json::Value& root = *parsed;
  if (!root.is_object()) {
    return invalid_argument(std::string("config: expected a JSON object, found ") +
                            json::kind_name(root.kind()));
  }
  const ConfigReader r(root);
  PANONAV_RETURN_IF_ERROR(r.check_keys());

  FredsnetConfig c;
  PANONAV_ASSIGN_OR_RETURN(std::string format, r.string_value("format", r.at("format")));
  if (format != kFormat) {
    return ConfigReader::bad("format", "\"" + std::string(kFormat) + "\"", r.at("format"));
  }
  const json::Value& version = r.at("version");
  if (!version.as_int64()) return ConfigReader::bad("version", "an integer", version);
  if (*version.as_int64() == 1) {
    return unsupported(
        "config key 'version': version 1 (head mediators named ScaleMediator.<i>.layer1.*, "
        "before the authors' exact names); upgrade the file with tools/upgrade_model.py");
  }
  if (*version.as_int64() != kVersion) {
    return unsupported("config key 'version': this reader knows version " +
                       std::to_string(kVersion) + ", found " + version.text());
  }
  PANONAV_ASSIGN_OR_RETURN(std::string precision, r.string_value("precision", r.at("precision")));
  if (precision != "fp32" && precision != "int8") {
    return unsupported(
        "config key 'precision': expected \"fp32\" or \"int8\" (the precisions of "
        "stored weights this reader supports), found \"" +
        precision + "\"");
  }
  c.precision = precision == "int8" ? Precision::kInt8 : Precision::kFp32;
  const json::Value* quant = root.find("quantisation");
  if (c.is_int8()) {
    if (quant == nullptr) {
      return invalid_argument("config: precision \"int8\" needs the key 'quantisation'");
    }
    PANONAV_ASSIGN_OR_RETURN(c.quantisation, parse_quantisation(*quant));
  } else if (quant != nullptr) {
    return invalid_argument("config: key 'quantisation' is only for precision \"int8\"");
  }

  PANONAV_ASSIGN_OR_RETURN(std::string backbone, r.string_value("backbone", r.at("backbone")));
  if (backbone == "resnet18") {
    c.backbone = Backbone::kResNet18;
  } else if (backbone == "resnet34") {
    c.backbone = Backbone::kResNet34;
  } else if (backbone == "resnet50") {
    c.backbone = Backbone::kResNet50;
  } else {
    return ConfigReader::bad("backbone", "one of \"resnet18\", \"resnet34\", \"resnet50\"",
                             r.at("backbone"));
  }

  PANONAV_ASSIGN_OR_RETURN(c.stem_width,
                           ConfigReader::width_value("stem_width", r.at("stem_width")));
  PANONAV_ASSIGN_OR_RETURN(c.stage_planes, r.widths<4>("stage_planes"));
  PANONAV_ASSIGN_OR_RETURN(c.latent, ConfigReader::width_value("latent", r.at("latent")));
  PANONAV_ASSIGN_OR_RETURN(c.decoder_tail, r.widths<2>("decoder_tail"));
  PANONAV_ASSIGN_OR_RETURN(c.head_width,
                           ConfigReader::width_value("head_width", r.at("head_width")));
  PANONAV_ASSIGN_OR_RETURN(
      c.num_classes,
      ConfigReader::int_value("num_classes", r.at("num_classes"), 1, 255, "an integer in 1..255"));
  PANONAV_ASSIGN_OR_RETURN(c.input_h, ConfigReader::size_value("input_h", r.at("input_h")));
  PANONAV_ASSIGN_OR_RETURN(c.input_w, ConfigReader::size_value("input_w", r.at("input_w")));
  PANONAV_ASSIGN_OR_RETURN(c.mean, r.floats3("mean", false));
  PANONAV_ASSIGN_OR_RETURN(c.std, r.floats3("std", true));

  const json::Value& names = r.at("class_names");
  PANONAV_RETURN_IF_ERROR(ConfigReader::array_of(
      "class_names", names, static_cast<std::size_t>(c.num_classes), " (num_classes)"));
  for (std::size_t i = 0; i < names.items().size(); ++i) {
    PANONAV_ASSIGN_OR_RETURN(
        std::string name,
        ConfigReader::string_value(ConfigReader::indexed("class_names", i), names.items()[i]));
    c.class_names.push_back(std::move(name));
  }
  return c;
}

}  // namespace panonav
