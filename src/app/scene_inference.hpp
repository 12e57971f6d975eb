// SPDX-License-Identifier: Apache-2.0
// What the pipeline's inference thread runs: one model input in, one sector scan out. The
// daemon uses Perception (engine + free space); tests put a decorator in between to inject
// inference faults.
#pragma once

#include <limits>

#include "panonav/engine.hpp"
#include "panonav/free_space.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

// What the free-space stage measured on the last successful run() (nav::FreeSpaceDiagnostics,
// reduced to what the daemon reports), for the stats line and the mount check's log line and
// health bit. Plain values, so reading it after each frame allocates nothing.
struct PerceptionReport {
  float depth_scale = std::numeric_limits<float>::quiet_NaN();  // NaN: nothing measures it
  bool mount_suspect = false;
  float mount_roll_rad = std::numeric_limits<float>::quiet_NaN();  // what the floor implies
  float mount_pitch_rad = std::numeric_limits<float>::quiet_NaN();
  float configured_roll_rad = 0.0f;  // what the configuration says
  float configured_pitch_rad = 0.0f;
};

class SceneInference {
 public:
  virtual ~SceneInference() = default;
  // `input`: input_height() x input_width() x 3 floats in [0, 1], tightly packed. Fills
  // out.count (= sectors()), its angle increment and sectors. Must not allocate.
  virtual Status run(const float* input, SectorScan& out) = 0;
  virtual int input_width() const = 0;
  virtual int input_height() const = 0;
  virtual int sectors() const = 0;
  // After a successful run(); the default (a stage without free-space diagnostics) reports
  // nothing. Must not allocate.
  virtual PerceptionReport report() const { return {}; }
  // After a successful run(), for the live view: the network's outputs and the free-space
  // diagnostics, valid until the next run(); null for a stage that has none.
  virtual const InferenceOutputs* last_outputs() const { return nullptr; }
  virtual const FreeSpaceDiagnostics* last_diagnostics() const { return nullptr; }
};

}  // namespace panonav::app
