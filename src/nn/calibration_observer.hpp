// SPDX-License-Identifier: Apache-2.0
// Calibration (docs/QUANTISATION.md, "Calibration and export"): watches a calibration graph's run
// and keeps, per tensor the int8 graph quantises, its range and tail quantiles over the frames
// seen. It sits beside the run loop, not in it: the engine tells it when a frame starts, when an
// operator has written its output and when the frame ends. Everything it needs is allocated when it
// is made, so even the first frame allocates nothing.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "kernels/f32_pointwise.hpp"
#include "nn/calibration.hpp"
#include "nn/graph.hpp"

namespace panonav::nn {

class CalibrationObserver {
 public:
  explicit CalibrationObserver(const Graph& g);

  void begin_frame();
  // Operator `i` of the graph has written `out`, a view of its output.
  void after_op(std::size_t i, const kernels::F32View& out);
  void end_frame();

  std::span<const ActivationRange> ranges() const { return ranges_; }
  std::span<const QuantisedConv> quantised_convs() const { return quant_convs_; }

 private:
  std::vector<int> tensor_of_op_;  // per op: the observed output tensor, -1 if none
  std::vector<int> range_of_;      // tensor -> index into ranges_, -1
  // Per range: this frame's extremes and p999 lo/hi, p9999 lo/hi.
  std::vector<float> frame_min_, frame_max_;
  std::vector<std::array<float, 4>> frame_q_;
  std::vector<float> values_;  // selection scratch, reserved for the largest observed output
  std::vector<ActivationRange> ranges_;
  std::vector<QuantisedConv> quant_convs_;
};

}  // namespace panonav::nn
