// SPDX-License-Identifier: Apache-2.0
// Every YUV row converter against the scalar reference, byte for byte: the SIMD variants this
// CPU runs, over widths that exercise their remainders, random samples that hit every clamp,
// and both ranges; and the planar reference against the interleaved one.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vision/row_resize_passes.hpp"
#include "vision/yuv_to_rgb.hpp"

namespace panonav::vision {
namespace {

std::vector<std::uint8_t> random_bytes(std::size_t n, unsigned seed) {
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) {
    seed = seed * 1664525u + 1013904223u;
    b = static_cast<std::uint8_t>(seed >> 24);
  }
  return v;
}

struct Variant {
  const char* name;
  YuvPlanarKernels k;
};

std::vector<Variant> variants(const YuvCoefficients& c) {
  std::vector<Variant> v;
#if defined(__SSE2__)
  v.push_back({"sse2", {"sse2", yuyv_row_to_planes__sse2, nv12_row_to_planes__sse2}});
#endif
#if defined(__x86_64__) || defined(_M_X64)
  if (__builtin_cpu_supports("avx2")) {
    v.push_back({"avx2", {"avx2", yuyv_row_to_planes__avx2, nv12_row_to_planes__avx2}});
  }
#endif
#if defined(__aarch64__)
  v.push_back({"neon", {"neon", yuyv_row_to_planes__neon, nv12_row_to_planes__neon}});
#endif
  v.push_back({"selected", yuv_planar_kernels(c)});
  return v;
}

TEST(YuvSimd, EveryVariantGivesTheReferenceBytes) {
  const int widths[] = {2, 6, 8, 10, 14, 16, 18, 30, 32, 34, 46, 62, 64, 1920};
  for (YuvRange range : {YuvRange::kLimited, YuvRange::kFull}) {
    const YuvCoefficients c = yuv_coefficients(range);
    for (int w : widths) {
      const std::size_t n = static_cast<std::size_t>(w);
      const std::vector<std::uint8_t> yuyv = random_bytes(2 * n, static_cast<unsigned>(w));
      const std::vector<std::uint8_t> luma = random_bytes(n, static_cast<unsigned>(w) + 7);
      const std::vector<std::uint8_t> uv = random_bytes(n, static_cast<unsigned>(w) + 13);
      std::vector<std::uint8_t> want(3 * n), got(3 * n), inter(3 * n);
      for (int format = 0; format < 2; ++format) {
        if (format == 0) {
          yuyv_row_to_planes__scalar(yuyv.data(), w, c, &want[0], &want[n], &want[2 * n]);
          yuyv_row_to_rgb(yuyv.data(), w, c, inter.data());
        } else {
          nv12_row_to_planes__scalar(luma.data(), uv.data(), w, c, &want[0], &want[n],
                                     &want[2 * n]);
          nv12_row_to_rgb(luma.data(), uv.data(), w, c, inter.data());
        }
        for (std::size_t x = 0; x < n; ++x) {
          for (std::size_t ch = 0; ch < 3; ++ch) {
            ASSERT_EQ(inter[3 * x + ch], want[ch * n + x]) << "planar vs interleaved, x " << x;
          }
        }
        for (const Variant& v : variants(c)) {
          SCOPED_TRACE(std::string(v.name) + (format == 0 ? " yuyv" : " nv12") + " width " +
                       std::to_string(w) + " " + yuv_range_name(range));
          std::fill(got.begin(), got.end(), 0xCD);
          if (format == 0) {
            v.k.yuyv(yuyv.data(), w, c, &got[0], &got[n], &got[2 * n]);
          } else {
            v.k.nv12(luma.data(), uv.data(), w, c, &got[0], &got[n], &got[2 * n]);
          }
          EXPECT_EQ(got, want);
        }
      }
    }
  }
}

// The resize passes of every instruction set give the same floats.
TEST(RowResizePasses, EveryVariantGivesTheBaselineBits) {
  const detail::RowResizePasses base = detail::row_resize_passes__baseline();
  std::vector<detail::RowResizePasses> others = {detail::best_row_resize_passes()};
#if defined(__x86_64__) || defined(_M_X64)
  if (__builtin_cpu_supports("avx2")) others.push_back(detail::row_resize_passes__avx2());
#endif
  const std::size_t n = 3 * 101;
  std::vector<std::vector<std::uint8_t>> rows;
  for (unsigned k = 0; k < 9; ++k) rows.push_back(random_bytes(n, 100 + k));
  std::vector<const std::uint8_t*> ptr;
  for (const auto& r : rows) ptr.push_back(r.data());
  const float w[9] = {0.1f, 0.3f, -0.05f, 0.2f, 0.15f, 0.1f, 0.05f, 0.1f, 0.05f};
  std::vector<std::int32_t> index;
  std::vector<float> weight;
  for (int x = 0; x < 40; ++x) {
    for (int k = 0; k < 9; ++k) {
      index.push_back((x * 2 + k) % 101);
      weight.push_back(w[k]);
    }
  }
  for (const auto& other : others) {
    for (int taps = 1; taps <= 9; ++taps) {
      SCOPED_TRACE(std::string(other.isa) + " taps " + std::to_string(taps));
      std::vector<float> a(n), b(n);
      base.vertical(ptr.data(), w, taps, n, a.data());
      other.vertical(ptr.data(), w, taps, n, b.data());
      EXPECT_EQ(a, b);
      // Taps laid out per output sample: reuse the first `taps` of each group of 9.
      std::vector<std::int32_t> idx;
      std::vector<float> wt;
      for (int x = 0; x < 40; ++x) {
        for (int k = 0; k < taps; ++k) {
          idx.push_back(index[x * 9 + k]);
          wt.push_back(weight[x * 9 + k]);
        }
      }
      std::vector<float> oa(120), ob(120);
      base.horizontal(a.data(), 101, idx.data(), wt.data(), taps, 40, oa.data());
      other.horizontal(a.data(), 101, idx.data(), wt.data(), taps, 40, ob.data());
      EXPECT_EQ(oa, ob);
    }
  }
}

}  // namespace
}  // namespace panonav::vision
