// SPDX-License-Identifier: Apache-2.0
#include "nn/calibration_observer.hpp"

#include <algorithm>
#include <limits>

namespace panonav::nn {

CalibrationObserver::CalibrationObserver(const Graph& g) {
  range_of_.assign(g.tensors.size(), -1);
  for (std::size_t t = 0; t < g.tensors.size(); ++t) {
    if (!g.tensors[t].quantised) continue;
    range_of_[t] = static_cast<int>(ranges_.size());
    ActivationRange r;
    r.name = g.tensors[t].name;
    ranges_.push_back(r);
  }
  frame_min_.assign(ranges_.size(), 0.0f);
  frame_max_.assign(ranges_.size(), 0.0f);
  frame_q_.assign(ranges_.size(), std::array<float, 4>{});
  // An op's output is observed unless a later op rewrites the same channels (which supersedes
  // it), and only if it is a quantised tensor.
  tensor_of_op_.assign(g.ops.size(), -1);
  std::size_t largest = 0;
  for (std::size_t i = 0; i < g.ops.size(); ++i) {
    const TensorRef o = g.ops[i].out;
    if (!o.valid() || range_of_[static_cast<std::size_t>(o.tensor)] < 0) continue;
    bool superseded = false;
    for (std::size_t j = i + 1; j < g.ops.size(); ++j) {
      const TensorRef q = g.ops[j].out;
      superseded = superseded || (q.tensor == o.tensor && q.c_offset == o.c_offset && q.c == o.c);
    }
    if (superseded) continue;
    tensor_of_op_[i] = o.tensor;
    const TensorDesc& d = g.tensors[static_cast<std::size_t>(o.tensor)];
    largest = std::max(largest, static_cast<std::size_t>(d.h) * static_cast<std::size_t>(d.w) *
                                    static_cast<std::size_t>(o.c));
  }
  values_.reserve(largest);
  for (const QuantConvInfo& q : g.quant_convs) {
    quant_convs_.push_back(
        QuantisedConv{q.store, q.bias, q.bn, q.bn_scale_only, q.input, q.group, q.output, q.prelu});
  }
}

void CalibrationObserver::begin_frame() {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::fill(frame_min_.begin(), frame_min_.end(), kInf);
  std::fill(frame_max_.begin(), frame_max_.end(), -kInf);
  std::fill(frame_q_.begin(), frame_q_.end(), std::array<float, 4>{kInf, -kInf, kInf, -kInf});
}

void CalibrationObserver::after_op(std::size_t i, const kernels::F32View& v) {
  const int t = tensor_of_op_[i];
  if (t < 0) return;
  const auto ri = static_cast<std::size_t>(range_of_[static_cast<std::size_t>(t)]);
  float lo = frame_min_[ri], hi = frame_max_[ri];
  values_.clear();
  for (int y = 0; y < v.h; ++y) {
    for (int x = 0; x < v.w; ++x) {
      const float* p = v.at(y, x);
      for (int c = 0; c < v.c; ++c) {
        lo = std::min(lo, p[c]);
        hi = std::max(hi, p[c]);
        values_.push_back(p[c]);
      }
    }
  }
  frame_min_[ri] = lo;
  frame_max_[ri] = hi;
  // Quantiles by selection; a tensor written in channel slices by several operators keeps the
  // widest of its slices' quantiles.
  const double tails[2] = {1e-3, 1e-4};
  for (int k = 0; k < 2; ++k) {
    const auto n = values_.size();
    const auto i_lo = static_cast<std::size_t>(tails[k] * static_cast<double>(n - 1));
    const auto i_hi = n - 1 - i_lo;
    std::nth_element(values_.begin(), values_.begin() + static_cast<std::ptrdiff_t>(i_lo),
                     values_.end());
    const float qlo = values_[i_lo];
    std::nth_element(values_.begin(), values_.begin() + static_cast<std::ptrdiff_t>(i_hi),
                     values_.end());
    const float qhi = values_[i_hi];
    frame_q_[ri][2 * k] = std::min(frame_q_[ri][2 * k], qlo);
    frame_q_[ri][2 * k + 1] = std::max(frame_q_[ri][2 * k + 1], qhi);
  }
}

void CalibrationObserver::end_frame() {
  for (std::size_t r = 0; r < ranges_.size(); ++r) {
    ActivationRange& a = ranges_[r];
    const double lo = frame_min_[r], hi = frame_max_[r];
    if (a.frames == 0) {
      a.min = lo;
      a.max = hi;
    }
    a.min = std::min(a.min, lo);
    a.max = std::max(a.max, hi);
    a.mean_min += (lo - a.mean_min) / static_cast<double>(a.frames + 1);
    a.mean_max += (hi - a.mean_max) / static_cast<double>(a.frames + 1);
    const std::array<float, 4>& q = frame_q_[r];
    const double w = 1.0 / static_cast<double>(a.frames + 1);
    a.p999_lo += (q[0] - a.p999_lo) * w;
    a.p999_hi += (q[1] - a.p999_hi) * w;
    a.p9999_lo += (q[2] - a.p9999_lo) * w;
    a.p9999_hi += (q[3] - a.p9999_hi) * w;
    ++a.frames;
  }
}

}  // namespace panonav::nn
