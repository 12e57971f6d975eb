// SPDX-License-Identifier: Apache-2.0
// The FreDSNet inference engine: a graph built once from a Model, activations planned into one
// arena (caller-provided or owned), weights packed once, a fixed thread pool. run() does no
// heap allocation and gives the same output bits for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "panonav/isa.hpp"
#include "panonav/model.hpp"
#include "panonav/status.hpp"

namespace panonav {

namespace nn {
struct EngineState;  // defined in the library, not part of the API
struct EngineAccess;
}  // namespace nn

struct EngineOptions {
  int threads = 1;         // including the calling thread
  std::optional<Isa> isa;  // unset: PANONAV_ISA if set, else the best this CPU runs
  bool profile = false;    // time every layer (adds two clock reads per layer)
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
  // "fp32" or "int8" (from the file's precision); "fp32-calibration" for the engines
  // `panonav calibrate` builds.
  const char* precision() const;

 private:
  friend struct nn::EngineAccess;  // calibration and the operator table (src/nn)
  explicit Engine(std::unique_ptr<nn::EngineState> state);
  std::unique_ptr<nn::EngineState> impl_;
};

}  // namespace panonav
