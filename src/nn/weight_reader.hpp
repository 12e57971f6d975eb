// SPDX-License-Identifier: Apache-2.0
// Reads validated tensors out of a Model and turns PyTorch layouts into the engine's: OIHW
// convolution weights to OHWI, eval-mode BatchNorm folded into the preceding convolution.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "panonav/model.hpp"
#include "panonav/status.hpp"

namespace panonav::nn {

class WeightReader {
 public:
  // model may be null: then every read returns zeros of the right size (shape-only builds for
  // planning and MAC counting).
  explicit WeightReader(const Model* model) : model_(model) {}

  bool has_weights() const { return model_ != nullptr; }
  // Copies tensor `name` (F32, `count` elements) out of the mapping.
  Result<std::vector<float>> read(const std::string& name, std::size_t count) const;
  Result<float> read_scalar(const std::string& name) const;
  // int8 files: tensor `name` of dtype I8 / I32 with `count` elements (zeros without a model).
  Result<std::vector<std::int8_t>> read_i8(const std::string& name, std::size_t count) const;
  Result<std::vector<std::int32_t>> read_i32(const std::string& name, std::size_t count) const;
  // OIHW [o][i][kh][kw] -> OHWI [o][kh][kw][i]; fp32 and int8 weights alike.
  template <typename T>
  static std::vector<T> oihw_to_ohwi(const std::vector<T>& w, int o, int i, int kh, int kw) {
    std::vector<T> out(w.size());
    for (int a = 0; a < o; ++a)
      for (int b = 0; b < i; ++b)
        for (int y = 0; y < kh; ++y)
          for (int x = 0; x < kw; ++x)
            out[((static_cast<std::size_t>(a) * kh + y) * kw + x) * i + b] =
                w[((static_cast<std::size_t>(a) * i + b) * kh + y) * kw + x];
    return out;
  }
  // Two OIHW convolutions of `o` outputs over `i` channels each, as one OHWI convolution over
  // the concatenated 2i channels: FastFC's conv_ll(loc) + conv_gl(glo) read the two halves of
  // one tensor, so one pass over [loc | glo] gives their sum (docs/FREDSNET.md).
  template <typename T>
  static std::vector<T> concat_inputs_ohwi(const std::vector<T>& first,
                                           const std::vector<T>& second, int o, int i, int k) {
    const std::vector<T> a = oihw_to_ohwi(first, o, i, k, k);
    const std::vector<T> b = oihw_to_ohwi(second, o, i, k, k);
    const auto ni = static_cast<std::size_t>(i);
    const auto taps = static_cast<std::size_t>(o) * static_cast<std::size_t>(k * k);
    std::vector<T> out(taps * 2 * ni);
    for (std::size_t t = 0; t < taps; ++t) {
      for (std::size_t c = 0; c < ni; ++c) {
        out[t * 2 * ni + c] = a[t * ni + c];
        out[t * 2 * ni + ni + c] = b[t * ni + c];
      }
    }
    return out;
  }
  // Folds BatchNorm `prefix` (eps 1e-5) into OHWI weights and bias of `out` channels:
  // w' = w * g / sqrt(v + eps), b' = (b - m) * g / sqrt(v + eps) + beta. Done in double.
  // BatchNorm `prefix` as y = scale * x + shift per channel (computed in double).
  Status batch_norm_affine(const std::string& prefix, int out, std::vector<double>& scale,
                           std::vector<double>& shift) const;
  // Multiplies OHWI weights and bias by scale per output channel; adds `shift` to the bias if
  // given.
  static void scale_conv(const std::vector<double>& scale, const std::vector<double>* shift,
                         std::vector<float>& weights, std::vector<float>& bias);
  Status fold_batch_norm(const std::string& prefix, int out, std::vector<float>& weights,
                         std::vector<float>& bias) const;

 private:
  const Model* model_;
};

}  // namespace panonav::nn
