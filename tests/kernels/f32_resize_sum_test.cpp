// SPDX-License-Identifier: Apache-2.0
// The fused fp32 resize-sum (every build this CPU runs) gives the bits of one plain resize of
// the first input followed by accumulating resizes of the others, as the engine ran it before:
// the heads' shapes (inputs from 1/16 of the output size up to the output size), channel counts
// with and without a 16-lane tail, alphas of either sign, output rows split, strided views.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "kernels/f32_pointwise.hpp"

namespace panonav::kernels {
namespace {

TEST(F32ResizeSum, SameBitsAsAccumulatingResizes) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> d(-5.0f, 5.0f);
  const F32ResizeSumKernel* variants = nullptr;
  const int nv = f32_resize_sum_variants(&variants);
  ASSERT_GE(nv, 1);
  const int oh = 16, ow = 150;  // more than two 64-column tap chunks
  for (int v = 0; v < nv; ++v) {
    for (int c : {1, 3, 16, 20, 128}) {
      for (int stride_extra : {0, 5}) {
        SCOPED_TRACE(std::string(variants[v].isa) + ", " + std::to_string(c) + " channels");
        const int n = 5;
        std::vector<std::vector<float>> bufs(n);
        F32View ins[n];
        float scales[n];
        for (int i = 0; i < n; ++i) {
          const int h = i == n - 1 ? oh : 1 + oh / (2 << i),
                    w = i == n - 1 ? ow : 1 + ow / (2 << i);
          const std::size_t stride = static_cast<std::size_t>(c + stride_extra);
          bufs[i].resize(static_cast<std::size_t>(h) * w * stride);
          for (auto& x : bufs[i]) x = d(rng);
          ins[i] = F32View{bufs[i].data(), h, w, c, stride};
          scales[i] = i == 0 ? 1.0f : d(rng) * 0.3f;
        }
        const std::size_t ostride = static_cast<std::size_t>(c + stride_extra);
        std::vector<float> ref(static_cast<std::size_t>(oh) * ow * ostride, 7.0f), got = ref;
        const F32View r{ref.data(), oh, ow, c, ostride}, g{got.data(), oh, ow, c, ostride};
        for (int i = 0; i < n; ++i) {
          ResizeParams p;
          p.mode = ResizeMode::kAlignCorners;
          p.accumulate = i > 0;
          p.input_scale = scales[i];
          f32_resize_bilinear__scalar(ins[i], r, p, 0, oh);
        }
        variants[v].fn(ins, scales, n, g, 0, 5);
        variants[v].fn(ins, scales, n, g, 5, oh);
        EXPECT_EQ(0, std::memcmp(ref.data(), got.data(), ref.size() * sizeof(float)));
      }
    }
  }
}

TEST(F32ResizeSum, KernelChoice) {
  EXPECT_STREQ(f32_resize_sum_kernel(false).isa, "scalar");
  const F32ResizeSumKernel* variants = nullptr;
  const int nv = f32_resize_sum_variants(&variants);
  EXPECT_STREQ(f32_resize_sum_kernel(true).isa, variants[nv - 1].isa);
}

}  // namespace
}  // namespace panonav::kernels
