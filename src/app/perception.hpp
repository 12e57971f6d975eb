// SPDX-License-Identifier: Apache-2.0
// One network input -> one sector scan: the engine's depth and labels, then the free-space
// sectors. Shared by the daemon's inference thread and `panonav replay`. create() sizes
// everything; run() allocates nothing.
#pragma once

#include "app/scene_inference.hpp"
#include "nav/free_space.hpp"
#include "panonav/engine.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

class Perception final : public SceneInference {
 public:
  // `engine` must outlive the Perception. The free-space tables are built for the engine's
  // output size.
  static Result<Perception> create(Engine& engine, const nav::FreeSpaceOptions& options);

  // `input`: the model's input, H x W x 3 floats in [0, 1], tightly packed. Fills out.count,
  // angle increment and sectors (timestamp and sequence stay the caller's).
  Status run(const float* input, SectorScan& out) override;

  // The last run()'s network outputs, valid until the next run().
  const InferenceOutputs& outputs() const { return outputs_; }
  const nav::FreeSpaceOptions& options() const { return free_space_.options(); }
  // The last run()'s depth scale and mount check (for `panonav replay --cloud`).
  const nav::FreeSpaceDiagnostics& diagnostics() const { return free_space_.diagnostics(); }
  int input_width() const override { return engine_->config().input_w; }
  int input_height() const override { return engine_->config().input_h; }
  int sectors() const override { return free_space_.options().sectors; }
  PerceptionReport report() const override;
  const InferenceOutputs* last_outputs() const override { return &outputs_; }
  const FreeSpaceDiagnostics* last_diagnostics() const override {
    return &free_space_.diagnostics();
  }

 private:
  Perception(Engine& engine, nav::FreeSpace free_space)
      : engine_(&engine), free_space_(std::move(free_space)) {}

  Engine* engine_;
  nav::FreeSpace free_space_;
  InferenceOutputs outputs_;
};

}  // namespace panonav::app
