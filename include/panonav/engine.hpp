// SPDX-License-Identifier: Apache-2.0
// The FreDSNet inference engine: a graph built once from a Model, activations planned into one
// arena (caller-provided or owned), weights packed once, a fixed thread pool. run() does no
// heap allocation and gives the same output bits for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "panonav/model.hpp"
#include "panonav/status.hpp"

namespace panonav {

struct EngineOptions {
  int threads = 1;       // including the calling thread
  std::string isa;       // "" = best for this CPU; else scalar, avx2, avx512, neon
  bool profile = false;  // time every layer (adds two clock reads per layer)
  // fp32 models only: build the int8 graph's operators and tensors in fp32 and record the
  // range of every tensor the int8 graph quantises (activation_ranges()). For calibration
  // (`panonav calibrate`, tools/quantize.py); outputs equal the fp32 graph's up to rounding.
  bool calibrate = false;
};

// Calibration: the observed range of one int8 tensor over the frames run so far.
struct ActivationRange {
  std::string name;
  double min = 0.0, max = 0.0;            // over all frames
  double mean_min = 0.0, mean_max = 0.0;  // per-frame minimum and maximum, averaged
  // Per-frame quantiles (0.1 % / 99.9 % and 0.01 % / 99.99 % of the tensor's values), averaged.
  double p999_lo = 0.0, p999_hi = 0.0, p9999_lo = 0.0, p9999_hi = 0.0;
  std::uint64_t frames = 0;
};

// Calibration: how the quantiser makes one int8 convolution from the fp32 file.
struct QuantisedConv {
  std::string store;  // X: X.weight in, X.qweight / X.wscale / X.bias_q out
  std::string bias;   // fp32 bias tensor, "" if none
  std::string bn;     // BatchNorm folded in, "" if none
  bool bn_scale_only = false;
  std::string input;   // the input activation (its scale is the bias scale's s_in)
  std::string group;   // non-empty: the group's convs share one weight scale per output channel
  std::string output;  // the output activation (s_out)
  std::string prelu;   // PReLU slope tensor, "" if none
};

// Views into the engine's arena, valid until the next run() or the engine's destruction.
struct InferenceOutputs {
  const float* depth = nullptr;          // H x W, metres
  const float* logits = nullptr;         // H x W x C (NHWC), after the head's ReLU
  const std::uint8_t* labels = nullptr;  // H x W, first maximum of the logits
  int height = 0, width = 0, classes = 0;
};

struct LayerProfile {
  std::string name;
  const char* kind = "";
  std::uint64_t macs = 0;
  double ms = 0.0;  // of the last run
};

struct MemoryReport {
  std::size_t arena_bytes = 0;              // planned activation + scratch arena
  std::size_t arena_lower_bound_bytes = 0;  // the most bytes alive at any one layer
  std::size_t weight_bytes = 0;             // packed weights and FFT tables, owned
};

class Engine {
 public:
  // Builds, binds weights, plans memory, packs. `arena` (64-byte aligned, at least
  // plan(model.config(), options)->arena_bytes) is used if given; else the engine owns one.
  static Result<Engine> create(const Model& model, const EngineOptions& options = {},
                               std::span<std::byte> arena = {});
  // Memory figures and MACs of a configuration without loading weights.
  struct Plan {
    MemoryReport memory;
    std::uint64_t macs_per_frame = 0;
  };
  static Result<Plan> plan(const FredsnetConfig& config, const EngineOptions& options = {});

  // The activation arena create() needs for `model` with `options`, in bytes.
  static Result<std::size_t> arena_bytes(const Model& model, const EngineOptions& options = {});

  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;
  ~Engine();

  // rgb: input_h x input_w x 3 floats in [0, 1], `row_stride` floats between rows (0 means
  // tightly packed). Normalisation happens inside, as in the network.
  Status run(const float* rgb, std::size_t row_stride, InferenceOutputs* out);

  const FredsnetConfig& config() const;
  MemoryReport memory() const;
  std::size_t arena_bytes() const { return memory().arena_bytes; }
  std::uint64_t macs_per_frame() const;
  int threads() const;
  const char* isa_name() const;
  // Per-layer timings of the last run (empty unless options.profile).
  std::span<const LayerProfile> profile() const;
  // "fp32", "int8" (from the file's precision) or "fp32-calibration".
  const char* precision() const;
  // Calibration engines only (else empty).
  std::span<const ActivationRange> activation_ranges() const;
  std::span<const QuantisedConv> quantised_convs() const;

  struct Impl;

 private:
  explicit Engine(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace panonav
