// SPDX-License-Identifier: Apache-2.0
// Rearranges OHWI weights once into the order the micro-kernels read them, so that a tile
// reads its weights as one forward stream. kChannels: per block of nr output channels, per
// reduction chunk, per tap, per input channel, one vector-padded row of output channels.
// kDot: per block, per tap, per vector of input channels, one vector per output channel.
#include <cstdint>
#include <string>

#include "kernels/f32_conv2d.hpp"
#include "kernels/f32_conv2d_layout.hpp"
#include "kernels/f32_conv2d_packed.hpp"

namespace panonav::kernels {

Status f32_conv2d_pack(const Conv2dParams& params, const F32Conv2dUkernel& ukernel,
                       std::span<std::byte> dst, PackedConv2d* out) {
  const Conv2dShape& s = params.shape;
  PANONAV_RETURN_IF_ERROR(f32_conv2d_check_shape(s));
  if (out == nullptr) return invalid_argument("conv2d pack: no output descriptor");
  if (params.weights == nullptr) return invalid_argument("conv2d pack: weights are required");
  if (params.activation == Activation::kPrelu && params.prelu_slopes == nullptr) {
    return invalid_argument("conv2d pack: PReLU needs prelu_slopes [cout]");
  }
  const bool dot = ukernel.kind == F32Conv2dUkernelKind::kDot;
  if (ukernel.fn == nullptr || ukernel.mr < 1 || ukernel.mr > kF32Conv2dMaxMr || ukernel.vw < 1 ||
      ukernel.nr < 1 || (!dot && ukernel.nr % ukernel.vw != 0)) {
    return invalid_argument("conv2d pack: malformed micro-kernel descriptor");
  }
  if (!isa_usable(ukernel.isa)) {
    return unsupported(std::string("conv2d pack: ") + ukernel.name + " needs " +
                       isa_name(ukernel.isa) + ", which this CPU or build cannot run");
  }
  const F32Conv2dLayout l = f32_conv2d_layout(s, ukernel);
  if (dst.size() < l.total_bytes) {
    return resource_exhausted("conv2d pack: buffer of " + std::to_string(dst.size()) +
                              " bytes, need " + std::to_string(l.total_bytes));
  }
  if (reinterpret_cast<std::uintptr_t>(dst.data()) % 64 != 0) {
    return invalid_argument("conv2d pack: buffer must be 64-byte aligned");
  }

  std::byte* base = dst.data();
  auto* w = reinterpret_cast<float*>(base + l.weights_offset);
  auto* bias = reinterpret_cast<float*>(base + l.bias_offset);
  auto* slopes = reinterpret_cast<float*>(base + l.slopes_offset);
  auto* zeros = reinterpret_cast<float*>(base + l.zeros_offset);
  const int nr = ukernel.nr;
  const std::size_t taps = static_cast<std::size_t>(l.taps);

  auto weight = [&](std::size_t co, std::size_t t, int ci) {
    return params.weights[(co * taps + t) * s.cin + ci];
  };
  for (int b = 0; dot && b < l.blocks; ++b) {
    // [tap][ci / vw][nc][vw]: one vector of input channels per output channel.
    const int nc = f32_conv2d_block_channels(s, nr, b);
    const int vw = ukernel.vw;
    const int vectors = (s.cin + vw - 1) / vw;
    float* wb = w + l.block_floats * static_cast<std::size_t>(b);
    for (std::size_t t = 0; t < taps; ++t) {
      for (int v = 0; v < vectors; ++v) {
        for (int j = 0; j < nc; ++j) {
          float* row = wb + ((t * vectors + v) * nc + j) * vw;
          const std::size_t co = static_cast<std::size_t>(b) * nr + j;
          for (int lane = 0; lane < vw; ++lane) {
            const int ci = v * vw + lane;
            row[lane] = ci < s.cin ? weight(co, t, ci) : 0.0f;
          }
        }
      }
    }
  }
  for (int b = 0; !dot && b < l.blocks; ++b) {
    const int nc = f32_conv2d_block_channels(s, nr, b);
    const int width = f32_conv2d_block_width(s, ukernel, b);
    float* wb = w + l.block_floats * static_cast<std::size_t>(b);
    for (int c0 = 0; c0 < s.cin; c0 += l.kc) {
      const int kcc = s.cin - c0 < l.kc ? s.cin - c0 : l.kc;
      float* wc = wb + taps * static_cast<std::size_t>(c0) * width;
      for (std::size_t t = 0; t < taps; ++t) {
        for (int ci = 0; ci < kcc; ++ci) {
          float* row = wc + (t * kcc + ci) * width;
          for (int j = 0; j < width; ++j) {
            const std::size_t co = static_cast<std::size_t>(b) * nr + j;
            row[j] = j < nc ? weight(co, t, c0 + ci) : 0.0f;
          }
        }
      }
    }
  }
  const std::size_t channels = static_cast<std::size_t>(l.blocks) * nr;
  for (std::size_t co = 0; co < channels; ++co) {
    const bool real = co < static_cast<std::size_t>(s.cout);
    bias[co] = real && params.bias != nullptr ? params.bias[co] : 0.0f;
    slopes[co] = real && params.prelu_slopes != nullptr ? params.prelu_slopes[co] : 0.0f;
  }
  for (int ci = 0; ci < s.cin; ++ci) zeros[ci] = 0.0f;

  PackedConv2d p;
  p.shape = s;
  p.activation = params.activation;
  p.residual_mode = params.residual_mode;
  p.ukernel = &ukernel;
  p.kc = l.kc;
  p.chunks = l.chunks;
  p.blocks = l.blocks;
  p.tiles = l.tiles;
  p.group_blocks = l.group_blocks;
  p.weights = w;
  p.bias = params.bias != nullptr ? bias : nullptr;
  p.slopes = params.activation == Activation::kPrelu ? slopes : nullptr;
  p.zeros = zeros;
  *out = p;
  return Status::ok();
}

}  // namespace panonav::kernels
