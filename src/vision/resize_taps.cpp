// SPDX-License-Identifier: Apache-2.0
#include "vision/resize_taps.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace panonav::vision::detail {
namespace {

// Keys' cubic convolution kernel with a = -0.75, the value PyTorch and OpenCV use (a = -0.5 is
// the textbook Catmull-Rom choice; -0.75 is slightly sharper).
constexpr double kCubicA = -0.75;

double cubic_weight(double distance) {
  const double d = std::abs(distance);
  if (d <= 1.0) return ((kCubicA + 2.0) * d - (kCubicA + 3.0)) * d * d + 1.0;
  if (d < 2.0) return ((kCubicA * d - 5.0 * kCubicA) * d + 8.0 * kCubicA) * d - 4.0 * kCubicA;
  return 0.0;
}

int clamp_index(long long i, int in) {
  return static_cast<int>(std::clamp<long long>(i, 0, static_cast<long long>(in) - 1));
}

// align_corners=False: output sample o has its centre at o + 0.5 in output units, which is
// (o + 0.5) * in / out in input units, i.e. source coordinate (o + 0.5) * in / out - 0.5.
double source_coordinate(int o, int in, int out) {
  return (static_cast<double>(o) + 0.5) * static_cast<double>(in) / static_cast<double>(out) - 0.5;
}

// The box [o * in / out, (o + 1) * in / out) in source units; with integers scaled by `out` the
// bounds are exact: [o * in, (o + 1) * in).
struct AreaSpan {
  long long begin;  // first source sample touched
  long long end;    // one past the last
};

AreaSpan area_span(int o, int in, int out) {
  const long long lo = static_cast<long long>(o) * in;
  const long long hi = lo + in;
  return {lo / out, (hi + out - 1) / out};
}

void fill_bilinear(int in, int out, int taps, std::int32_t* index, float* weight) {
  for (int o = 0; o < out; ++o) {
    // Unlike the cubic case, PyTorch clamps negative coordinates to 0 here, so the first output
    // samples copy the edge instead of extrapolating.
    const double x = std::max(source_coordinate(o, in, out), 0.0);
    const int i0 = std::min(static_cast<int>(x), in - 1);
    const int i1 = std::min(i0 + 1, in - 1);
    const double t = std::clamp(x - i0, 0.0, 1.0);
    std::int32_t* idx = index + static_cast<std::ptrdiff_t>(o) * taps;
    float* w = weight + static_cast<std::ptrdiff_t>(o) * taps;
    idx[0] = i0;
    idx[1] = i1;
    w[0] = static_cast<float>(1.0 - t);
    w[1] = static_cast<float>(t);
  }
}

void fill_bicubic(int in, int out, int taps, std::int32_t* index, float* weight) {
  for (int o = 0; o < out; ++o) {
    const double x = source_coordinate(o, in, out);
    const double base = std::floor(x);
    const double t = x - base;
    std::int32_t* idx = index + static_cast<std::ptrdiff_t>(o) * taps;
    float* w = weight + static_cast<std::ptrdiff_t>(o) * taps;
    for (int k = 0; k < 4; ++k) {
      idx[k] = clamp_index(static_cast<long long>(base) - 1 + k, in);
      w[k] = static_cast<float>(cubic_weight(t + 1.0 - k));
    }
  }
}

void fill_area(int in, int out, int taps, std::int32_t* index, float* weight) {
  for (int o = 0; o < out; ++o) {
    const AreaSpan span = area_span(o, in, out);
    const long long lo = static_cast<long long>(o) * in;
    const long long hi = lo + in;
    std::int32_t* idx = index + static_cast<std::ptrdiff_t>(o) * taps;
    float* w = weight + static_cast<std::ptrdiff_t>(o) * taps;
    int k = 0;
    for (long long i = span.begin; i < span.end; ++i, ++k) {
      // Overlap of source sample [i, i + 1) with the box, both scaled by `out`.
      const long long overlap = std::min(hi, (i + 1) * out) - std::max(lo, i * out);
      idx[k] = static_cast<std::int32_t>(i);
      w[k] = static_cast<float>(static_cast<double>(overlap) / static_cast<double>(in));
    }
    for (; k < taps; ++k) {
      idx[k] = static_cast<std::int32_t>(span.end - 1);
      w[k] = 0.0f;
    }
  }
}

}  // namespace

int resize_tap_count(ResizeFilter filter, int in, int out) {
  switch (filter) {
    case ResizeFilter::kBilinear:
      return 2;
    case ResizeFilter::kBicubic:
      return 4;
    case ResizeFilter::kArea: {
      long long widest = 1;
      for (int o = 0; o < out; ++o) {
        const AreaSpan span = area_span(o, in, out);
        widest = std::max(widest, span.end - span.begin);
      }
      return static_cast<int>(widest);
    }
  }
  return 0;
}

void fill_resize_taps(ResizeFilter filter, int in, int out, int taps, std::int32_t* index,
                      float* weight) {
  switch (filter) {
    case ResizeFilter::kBilinear:
      fill_bilinear(in, out, taps, index, weight);
      return;
    case ResizeFilter::kBicubic:
      fill_bicubic(in, out, taps, index, weight);
      return;
    case ResizeFilter::kArea:
      fill_area(in, out, taps, index, weight);
      return;
  }
}

}  // namespace panonav::vision::detail
