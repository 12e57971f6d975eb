// SPDX-License-Identifier: Apache-2.0
// A FreDSNet weight file: a memory-mapped .safetensors file whose metadata carries the
// architecture configuration and whose every tensor has been checked against it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "panonav/status.hpp"

namespace panonav {

enum class Backbone : std::uint8_t { kResNet18, kResNet34, kResNet50 };

// int8 files only (precision "int8"): the per-tensor activation parameters of the
// "quantisation" metadata document (docs/MODEL_FORMAT.md, "int8 models").
struct ActivationQuant {
  std::string name;  // the engine graph's tensor name
  float scale = 1.0f;
  int zero_point = 0;
};
// How the spectral (FFT) operators of an int8 file run: "float" (float islands) or "int".
enum class SpectralPrecision : std::uint8_t { kFloat, kInt };
// The depth head of an int8 file: "int8", or "float": its full-resolution sum and output
// convolution in fp32 (its mediators stay int8; the output conv's int8 weights are dequantised).
enum class DepthHeadPrecision : std::uint8_t { kInt8, kFloat };
// The precision of the stored weights: "fp32" or "int8".
enum class Precision : std::uint8_t { kFp32, kInt8 };
// The spellings of the configuration document (docs/MODEL_FORMAT.md).
const char* precision_name(Precision precision);
const char* precision_name(SpectralPrecision precision);
const char* precision_name(DepthHeadPrecision precision);

struct QuantisationConfig {
  SpectralPrecision spectral = SpectralPrecision::kFloat;
  DepthHeadPrecision depth_head = DepthHeadPrecision::kInt8;
  std::vector<ActivationQuant> activations;  // in document order, names unique
  const ActivationQuant* find(std::string_view name) const {
    for (const ActivationQuant& a : activations) {
      if (a.name == name) return &a;
    }
    return nullptr;
  }
};

// The widths that generalise the published network (docs/MODEL_FORMAT.md, "Metadata").
// Feature widths f1..f4 follow from the backbone: stage_planes[i] * (4 for ResNet-50, else 1).
struct FredsnetConfig {
  Backbone backbone = Backbone::kResNet50;
  int stem_width = 64;
  std::array<int, 4> stage_planes = {64, 128, 256, 512};
  int latent = 1024;                           // width of z
  std::array<int, 2> decoder_tail = {64, 16};  // widths of d5, d6
  int head_width = 128;                        // ScaleMediator output width in both heads
  int num_classes = 14;
  int input_h = 256;
  int input_w = 512;
  std::array<float, 3> mean = {0.485f, 0.456f, 0.406f};
  std::array<float, 3> std = {0.229f, 0.224f, 0.225f};
  std::vector<std::string> class_names;  // num_classes entries
  Precision precision = Precision::kFp32;
  QuantisationConfig quantisation;  // int8 only

  bool is_int8() const { return precision == Precision::kInt8; }

  int expansion() const { return backbone == Backbone::kResNet50 ? 4 : 1; }
  int feature_width(int i) const { return stage_planes[static_cast<std::size_t>(i)] * expansion(); }
};

enum class DType : std::uint8_t { kF32, kF16, kBF16, kI8, kU8, kI16, kI32, kI64, kF64, kBool };
const char* dtype_name(DType d);

struct TensorInfo {
  std::string name;
  DType dtype = DType::kF32;
  std::vector<std::int64_t> shape;
  std::span<const std::byte> data;  // points into the mapping; may be unaligned
  std::int64_t element_count() const;
};

// What the configuration says a tensor must be.
struct TensorSpec {
  std::string name;
  std::vector<std::int64_t> shape;
  DType dtype = DType::kF32;
};

class Model {
 public:
  // mmaps `path`, parses the safetensors header and the configuration in its metadata, and
  // checks every tensor (name, dtype, shape, byte range) against expected_tensors(config).
  // Every failure names the file and the tensor or field that is wrong.
  static Result<Model> load(const std::string& path);
  // The same checks on bytes the caller keeps alive (tests, fuzzing, embedded flash images).
  static Result<Model> from_bytes(std::span<const std::byte> bytes, std::string source_name);
  // Error codes of both: NotFound (no such file, no configuration in the metadata, a missing
  // tensor), IoError (the file cannot be read), DataLoss (truncated or inconsistent file),
  // Unsupported (a dtype the configuration does not allow, an unknown dtype, config version or
  // precision),
  // InvalidArgument (a configuration rule broken, an unexpected tensor, a wrong shape).

  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  ~Model();

  const FredsnetConfig& config() const;
  // nullptr if absent.
  const TensorInfo* find(std::string_view name) const;
  // In the order of expected_tensors(config()), whatever the order in the file.
  std::span<const TensorInfo> tensors() const;
  const std::string& source_name() const;
  // A "__metadata__" entry of the file as stored (nullptr if absent): "panonav" is the
  // configuration, "panonav.provenance" where the weights came from (docs/MODEL_FORMAT.md).
  const std::string* metadata(std::string_view key) const;

 private:
  struct Impl;
  // The checks of load() and from_bytes() on the file's bytes.
  static Result<std::unique_ptr<Impl>> validate(std::span<const std::byte> bytes,
                                                std::string source);
  // A moved-from Model may only be assigned to or destroyed.
  explicit Model(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Parses the JSON configuration stored under the "panonav" metadata key; checks every value.
// Every key is required and unknown keys are refused. Beyond MODEL_FORMAT.md's rules, widths
// are capped at 65536 and input_h/input_w at 16384 so that no shape arithmetic can overflow.
Result<FredsnetConfig> parse_fredsnet_config(std::string_view json);
// The exact set of tensors (published names, PyTorch NCHW/OIHW shapes) the forward pass uses,
// in forward order: backbone, encoder, decoder, semantic head, depth head. `config` is
// assumed valid (as parse_fredsnet_config returns it).
// For an int8 configuration (is_int8()): the int8 layout of docs/MODEL_FORMAT.md, i.e. every
// convolution outside the spectral float islands as X.qweight (I8), X.wscale and X.bias_q
// (I32), no BatchNorm tensors except those of the float islands' spectral convolutions.
std::vector<TensorSpec> expected_tensors(const FredsnetConfig& config);

}  // namespace panonav
