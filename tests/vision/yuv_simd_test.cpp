// SPDX-License-Identifier: Apache-2.0
// Every YUV row converter against the scalar reference, byte for byte: the variant of every ISA
// this CPU runs, over widths that exercise their remainders, random samples that hit every clamp,
// and both ranges; and the planar reference against the interleaved one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "kernels/dispatch.hpp"
#include "vision/preprocessor.hpp"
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
  for (kernels::Isa isa : kernels::usable_isas()) {
    v.push_back({kernels::isa_name(isa), yuv_planar_kernels(c, isa)});
  }
  v.push_back({"selected", yuv_planar_kernels(c)});
  return v;
}

// Sets PANONAV_ISA for one scope and puts the previous value back.
class ScopedIsaEnv {
 public:
  explicit ScopedIsaEnv(const char* value) {
    const char* old = std::getenv("PANONAV_ISA");
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv("PANONAV_ISA", value, 1);
  }
  ~ScopedIsaEnv() {
    if (had_) {
      setenv("PANONAV_ISA", old_.c_str(), 1);
    } else {
      unsetenv("PANONAV_ISA");
    }
  }
  ScopedIsaEnv(const ScopedIsaEnv&) = delete;
  ScopedIsaEnv& operator=(const ScopedIsaEnv&) = delete;

 private:
  bool had_ = false;
  std::string old_;
};

// The camera-frame paths take their ISA from kernels::selected_isa() as the engine does, so
// PANONAV_ISA=scalar runs the reference loops there too (and an ISA the CPU lacks is never run).
TEST(VisionIsa, PanonavIsaScalarSelectsTheReferenceLoops) {
  const YuvCoefficients c = yuv_coefficients(YuvRange::kLimited);
  {
    ScopedIsaEnv env("scalar");
    EXPECT_STREQ(yuv_planar_kernels(c).isa, "scalar");
    EXPECT_STREQ(detail::best_row_resize_passes().isa, "baseline");
  }
  {
    ScopedIsaEnv env("no-such-isa");
    EXPECT_STREQ(yuv_planar_kernels(c).isa, "scalar");
    EXPECT_STREQ(detail::best_row_resize_passes().isa, "baseline");
  }
  for (kernels::Isa isa : kernels::usable_isas()) {
    ScopedIsaEnv env(kernels::isa_name(isa));
    SCOPED_TRACE(kernels::isa_name(isa));
    EXPECT_STREQ(yuv_planar_kernels(c).isa, yuv_planar_kernels(c, isa).isa);
    EXPECT_STREQ(detail::best_row_resize_passes().isa, detail::row_resize_passes(isa).isa);
  }
}

// A caller with an ISA of its own (the engine's --isa) passes it to the preprocessor, which
// then uses it for both the conversion and the resize, and refuses one this CPU cannot run.
TEST(VisionIsa, PreprocessorTakesTheCallersIsa) {
  PreprocessOptions o;
  o.format = PixelFormat::kYuyv;
  o.width = 64;
  o.height = 32;
  o.target_width = 32;
  o.target_height = 16;
  for (kernels::Isa isa : kernels::usable_isas()) {
    SCOPED_TRACE(kernels::isa_name(isa));
    o.isa = isa;
    Result<Preprocessor> p = Preprocessor::create(o);
    ASSERT_TRUE(p.is_ok()) << p.status().to_string();
    const YuvCoefficients c = yuv_coefficients(o.yuv_range);
    EXPECT_STREQ(p->yuv_isa(), yuv_planar_kernels(c, isa).isa);
    EXPECT_STREQ(p->resize_isa(), detail::row_resize_passes(isa).isa);
  }
  o.isa = kernels::Isa::kScalar;
  Result<Preprocessor> scalar = Preprocessor::create(o);
  ASSERT_TRUE(scalar.is_ok());
  EXPECT_STREQ(scalar->yuv_isa(), "scalar");
  EXPECT_STREQ(scalar->resize_isa(), "baseline");
  for (kernels::Isa isa : {kernels::Isa::kAvx2, kernels::Isa::kAvx512, kernels::Isa::kNeon}) {
    if (kernels::isa_usable(isa)) continue;
    o.isa = isa;
    EXPECT_FALSE(Preprocessor::create(o).is_ok()) << kernels::isa_name(isa);
  }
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
  for (kernels::Isa isa : kernels::usable_isas()) others.push_back(detail::row_resize_passes(isa));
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
