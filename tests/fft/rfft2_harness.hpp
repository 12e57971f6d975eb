// SPDX-License-Identifier: Apache-2.0
// Shared plumbing for the rfft2 tests: plans in aligned storage, channel-slice tensors with
// sentinel-filled surroundings, random data, and error measures against the references.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "dft_reference.hpp"
#include "fft/rfft2.hpp"

namespace panonav::fft::testing {

inline constexpr double kRelTolerance = 1e-5;
// A value no transform produces, so an overwritten sentinel is always noticed.
inline constexpr float kSentinel = -7.0e30f;

struct Size {
  int h;
  int w;
};

inline void PrintTo(const Size& s, std::ostream* os) {
  *os << s.h << "x" << s.w;
}

// Powers of two, the radices 3 and 5, primes left to the direct-DFT radix (7 ... 97) on
// both axes, composites of them (9, 25, 49), and the network's and the small models' sizes.
inline const std::vector<Size> kTestSizes = {
    {1, 2},  {1, 4},   {2, 2},   {3, 6},   {4, 8},   {5, 10},  {6, 12},   {7, 14},    {8, 16},
    {9, 18}, {11, 22}, {13, 26}, {16, 32}, {24, 48}, {32, 64}, {64, 128}, {128, 256}, {256, 512},
    {3, 2},  {12, 24}, {49, 34}, {10, 50}, {17, 4},  {2, 98},  {97, 134}};

// The references cost O(H W (H + W)) per channel, so the largest sizes run with 1 channel (one
// lane) and, up to 128 x 256, 17 channels (a ragged lane block); the rest get all four counts.
inline std::vector<int> test_channel_counts(Size s) {
  constexpr long long kBudget = 64 * 128 * 17;
  std::vector<int> out;
  for (int c : {1, 3, 8, 17}) {
    const long long work = static_cast<long long>(s.h) * s.w * c;
    if (work <= kBudget || c == 1 || (c == 17 && s.h * s.w <= 128 * 256)) out.push_back(c);
  }
  return out;
}

struct OwnedPlan {
  AlignedBuffer storage;
  Rfft2Plan plan;
};

inline std::string testing_size_label(int h, int w, int channels) {
  return "H=" + std::to_string(h) + " W=" + std::to_string(w) + " C=" + std::to_string(channels);
}

inline OwnedPlan make_plan(int h, int w) {
  OwnedPlan p{AlignedBuffer(Rfft2Plan::persistent_bytes(h, w)), Rfft2Plan()};
  const Status s = p.plan.init(h, w, p.storage.span());
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  return p;
}

inline AlignedBuffer make_scratch(int h, int w, int channels) {
  return AlignedBuffer(std::max<std::size_t>(1, Rfft2Plan::scratch_bytes(h, w, channels)));
}

// H x W pixels of `stride` floats; the view covers channels [offset, offset + channels).
struct SliceTensor {
  int h = 0;
  int w = 0;
  std::size_t stride = 0;
  std::size_t offset = 0;
  int channels = 0;
  std::vector<float> data;

  SliceTensor(int h_, int w_, int channels_, std::size_t stride_ = 0, std::size_t offset_ = 0)
      : h(h_),
        w(w_),
        stride(stride_ == 0 ? static_cast<std::size_t>(channels_) : stride_),
        offset(offset_),
        channels(channels_),
        data(static_cast<std::size_t>(h_) * static_cast<std::size_t>(w_) * stride, kSentinel) {}

  float* view() { return data.data() + offset; }
  const float* view() const { return data.data() + offset; }
  std::size_t index(int y, int x, int c) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
            static_cast<std::size_t>(x)) *
               stride +
           offset + static_cast<std::size_t>(c);
  }
  float& at(int y, int x, int c) { return data[index(y, x, c)]; }
  float at(int y, int x, int c) const { return data[index(y, x, c)]; }
};

inline void fill_random(SliceTensor& t, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int y = 0; y < t.h; ++y)
    for (int x = 0; x < t.w; ++x)
      for (int c = 0; c < t.channels; ++c) t.at(y, x, c) = u(rng);
}

inline std::vector<double> channel_of(const SliceTensor& t, int c) {
  std::vector<double> v(static_cast<std::size_t>(t.h) * static_cast<std::size_t>(t.w));
  for (int y = 0; y < t.h; ++y)
    for (int x = 0; x < t.w; ++x) v[static_cast<std::size_t>(y) * t.w + x] = t.at(y, x, c);
  return v;
}

// A spectrum tensor (H x 2Wf) channel as H x Wf complex bins.
inline std::vector<cd> spectrum_of(const SliceTensor& t, int c) {
  const int wf = t.w / 2;
  std::vector<cd> v(static_cast<std::size_t>(t.h) * static_cast<std::size_t>(wf));
  for (int y = 0; y < t.h; ++y)
    for (int k = 0; k < wf; ++k)
      v[static_cast<std::size_t>(y) * wf + k] = cd(t.at(y, k, c), t.at(y, wf + k, c));
  return v;
}

struct ErrorStats {
  double max_err = 0;  // largest |component error|
  double scale = 0;    // largest |reference value|
  double ratio() const { return scale > 0 ? max_err / scale : max_err; }
  void merge(const ErrorStats& o) {
    max_err = std::max(max_err, o.max_err);
    scale = std::max(scale, o.scale);
  }
};

inline ErrorStats compare_spectrum(const SliceTensor& out, int c, const std::vector<cd>& ref) {
  const std::vector<cd> got = spectrum_of(out, c);
  ErrorStats e;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    e.scale = std::max(e.scale, std::abs(ref[i]));
    e.max_err = std::max({e.max_err, std::abs(got[i].real() - ref[i].real()),
                          std::abs(got[i].imag() - ref[i].imag())});
  }
  return e;
}

inline ErrorStats compare_real(const SliceTensor& out, int c, const std::vector<double>& ref) {
  ErrorStats e;
  for (int y = 0; y < out.h; ++y) {
    for (int x = 0; x < out.w; ++x) {
      const double r = ref[static_cast<std::size_t>(y) * out.w + x];
      e.scale = std::max(e.scale, std::abs(r));
      e.max_err = std::max(e.max_err, std::abs(out.at(y, x, c) - r));
    }
  }
  return e;
}

// Counts floats of `t.data` that differ from the sentinel outside channels [cb, ce) of the view.
inline int touched_outside(const SliceTensor& t, int cb, int ce) {
  std::vector<bool> inside(t.data.size(), false);
  for (int y = 0; y < t.h; ++y)
    for (int x = 0; x < t.w; ++x)
      for (int c = cb; c < ce; ++c) inside[t.index(y, x, c)] = true;
  int touched = 0;
  for (std::size_t i = 0; i < t.data.size(); ++i) {
    if (!inside[i] && std::memcmp(&t.data[i], &kSentinel, sizeof(float)) != 0) ++touched;
  }
  return touched;
}

}  // namespace panonav::fft::testing
