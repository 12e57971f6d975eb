// SPDX-License-Identifier: Apache-2.0
// Calibration engines (docs/QUANTISATION.md, "Calibration and export"): an fp32 model run through
// the int8 graph's operators in fp32, recording the range of every tensor the int8 graph
// quantises. Used by `panonav calibrate` and tools/quantize.py; not part of the installed API,
// whose engines only infer.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "panonav/engine.hpp"

namespace panonav {

// The observed range of one int8 tensor over the frames run so far.
struct ActivationRange {
  std::string name;
  double min = 0.0, max = 0.0;            // over all frames
  double mean_min = 0.0, mean_max = 0.0;  // per-frame minimum and maximum, averaged
  // Per-frame quantiles (0.1 % / 99.9 % and 0.01 % / 99.99 % of the tensor's values), averaged.
  double p999_lo = 0.0, p999_hi = 0.0, p9999_lo = 0.0, p9999_hi = 0.0;
  std::uint64_t frames = 0;
};

// How the quantiser makes one int8 convolution from the fp32 file.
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

namespace nn {

// An engine whose outputs equal the fp32 graph's up to rounding and whose run() also records
// ranges; InvalidArgument for an int8 model. Like every engine, even its first run() allocates
// nothing.
Result<Engine> create_calibration_engine(const Model& model, const EngineOptions& options = {});

// Empty for engines that do not calibrate.
std::span<const ActivationRange> activation_ranges(const Engine& engine);
std::span<const QuantisedConv> quantised_convs(const Engine& engine);

}  // namespace nn
}  // namespace panonav
