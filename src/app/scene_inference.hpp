// SPDX-License-Identifier: Apache-2.0
// What the pipeline's inference thread runs: one model input in, one sector scan out. The
// daemon uses Perception (engine + free space); tests put a decorator in between to inject
// inference faults.
#pragma once

#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

class SceneInference {
 public:
  virtual ~SceneInference() = default;
  // `input`: input_height() x input_width() x 3 floats in [0, 1], tightly packed. Fills
  // out.count (= sectors()), its angle increment and sectors. Must not allocate.
  virtual Status run(const float* input, SectorScan& out) = 0;
  virtual int input_width() const = 0;
  virtual int input_height() const = 0;
  virtual int sectors() const = 0;
};

}  // namespace panonav::app
