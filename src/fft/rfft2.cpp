// SPDX-License-Identifier: Apache-2.0
// Forward: real-to-complex over W for each row (a W/2-point complex FFT of the even/odd samples
// packed as re/im, then the usual split into the W/2+1 bins), written straight into the
// output; then a complex FFT over H of each output column, in place. Inverse: complex FFT over
// H of each spectrum column into the output, packed so that a row of W floats holds exactly
// what the complex-to-real step reads (Re Y0, Re Y[W/2], then Y1..Y[W/2-1]); then the reverse
// split and a W/2-point inverse FFT per row, in place. The output doubles as the intermediate,
// so the scratch only needs room for a few gathered rows or columns.
#include "fft/rfft2.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>

#include "fft/complex_fft.hpp"
#include "fft/rfft_split.hpp"
#include "fft/span_carver.hpp"

namespace panonav::fft {
namespace {

using detail::ComplexFftPlan;
using detail::SpanCarver;
using detail::SplitView;

// Floats per gathered element: a block of channels, times as many rows or columns as fit, so
// that even a 1- or 3-channel tensor gives the butterflies long contiguous runs.
constexpr int kLaneBudget = 64;

struct PlanState {
  int h = 0;
  int w = 0;
  int half = 0;        // W / 2
  ComplexFftPlan col;  // length H
  ComplexFftPlan row;  // length W / 2
  // W/2 + 1 factors exp(-2 pi i k / W) for the real/complex split.
  const float* split_re = nullptr;
  const float* split_im = nullptr;
};

Status validate(int h, int w) {
  if (h < 1 || w < 1) {
    return invalid_argument("rfft2: sizes must be positive, got H=" + std::to_string(h) +
                            " W=" + std::to_string(w));
  }
  if (w % 2 != 0) {
    return invalid_argument("rfft2: W must be even, got W=" + std::to_string(w));
  }
  if (h > detail::kMaxFftLength || w / 2 > detail::kMaxFftLength) {
    return invalid_argument("rfft2: sizes above " + std::to_string(detail::kMaxFftLength) +
                            " are not supported, got H=" + std::to_string(h) +
                            " W=" + std::to_string(w));
  }
  return Status::ok();
}

// The whole persistent layout, run once measuring and once for real.
PlanState* lay_out(int h, int w, SpanCarver& carver) {
  PlanState* placed = carver.take<PlanState>(1);
  PlanState measured;
  PlanState& st = placed != nullptr ? *new (placed) PlanState{} : measured;
  st.h = h;
  st.w = w;
  st.half = w / 2;
  if (!detail::build_complex_fft(h, carver, st.col)) return nullptr;
  if (!detail::build_complex_fft(st.half, carver, st.row)) return nullptr;
  const std::size_t bins = static_cast<std::size_t>(st.half) + 1;
  float* re = carver.take<float>(bins);
  float* im = carver.take<float>(bins);
  if (carver.measuring() || carver.overflowed()) return nullptr;
  for (std::size_t k = 0; k < bins; ++k) {
    detail::unit_root(static_cast<std::int64_t>(k), w, re[k], im[k]);
  }
  st.split_re = re;
  st.split_im = im;
  return placed;
}

std::size_t lanes_bound(int channels, int count) {
  return static_cast<std::size_t>(
      std::min<long long>(kLaneBudget, static_cast<long long>(channels) * count));
}

struct Scratch {
  SplitView a;
  SplitView b;
};

// Both the size query and every call carve the scratch the same way.
Scratch carve_scratch(SpanCarver& carver, int h, int w, int channels) {
  const int half = w / 2;
  const std::size_t floats = std::max(static_cast<std::size_t>(h) * lanes_bound(channels, half + 1),
                                      static_cast<std::size_t>(half) * lanes_bound(channels, h));
  Scratch s;
  s.a.re = carver.take<float>(floats);
  s.a.im = carver.take<float>(floats);
  s.b.re = carver.take<float>(floats);
  s.b.im = carver.take<float>(floats);
  return s;
}

// Contract violations (no successful init, a scratch smaller than scratch_bytes) would
// otherwise be silent out-of-bounds accesses on the per-frame path; stopping loudly is the
// lesser evil.
[[noreturn]] void too_small_scratch(std::size_t have, std::size_t need) {
  std::fprintf(stderr, "panonav rfft2: scratch of %zu bytes, needs %zu (see scratch_bytes)\n", have,
               need);
  std::abort();
}

[[noreturn]] void not_initialised() {
  std::fprintf(stderr, "panonav rfft2: forward/inverse on a plan without a successful init()\n");
  std::abort();
}

const PlanState& checked_state(const void* state) {
  if (state == nullptr) not_initialised();
  return *static_cast<const PlanState*>(state);
}

Scratch checked_scratch(std::span<std::byte> scratch, const PlanState& st, int channels) {
  SpanCarver carver(scratch);
  Scratch s = carve_scratch(carver, st.h, st.w, channels);
  if (carver.overflowed()) too_small_scratch(scratch.size(), carver.used());
  return s;
}

inline void copy_lanes(int n, const float* __restrict src, float* __restrict dst) {
  for (int c = 0; c < n; ++c) dst[c] = src[c];
}

// Pixel (y, x) of a view whose rows are `width` pixels of `stride` floats.
inline std::size_t pixel(int y, int x, int width, std::size_t stride) {
  return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
          static_cast<std::size_t>(x)) *
         stride;
}

void forward_rows(const PlanState& st, const float* in, std::size_t ips, float* out,
                  std::size_t ops, int c0, int cb, const Scratch& s) {
  const int half = st.half;
  const int bins = half + 1;
  const int group = std::min(st.h, std::max(1, kLaneBudget / cb));
  for (int r0 = 0; r0 < st.h; r0 += group) {
    const int rows = std::min(group, st.h - r0);
    const std::size_t lanes = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cb);
    for (int n = 0; n < half; ++n) {
      for (int r = 0; r < rows; ++r) {
        const float* px = in + pixel(r0 + r, 2 * n, st.w, ips) + c0;
        const std::size_t at =
            static_cast<std::size_t>(n) * lanes + static_cast<std::size_t>(r) * cb;
        copy_lanes(cb, px, s.a.re + at);
        copy_lanes(cb, px + ips, s.a.im + at);
      }
    }
    const SplitView z = detail::run_complex_fft(st.row, lanes, s.a, s.b);
    for (int k = 0; k < bins; ++k) {
      const std::size_t ka = static_cast<std::size_t>(k % half) * lanes;
      const std::size_t kb = static_cast<std::size_t>((half - k) % half) * lanes;
      for (int r = 0; r < rows; ++r) {
        const std::size_t lane0 = static_cast<std::size_t>(r) * cb;
        float* o = out + pixel(r0 + r, k, 2 * bins, ops) + c0;
        detail::split_forward(cb, z.re + ka + lane0, z.im + ka + lane0, z.re + kb + lane0,
                              z.im + kb + lane0, st.split_re[k], st.split_im[k], o,
                              o + static_cast<std::size_t>(bins) * ops);
      }
    }
  }
}

// In-place complex FFT over H of spectrum columns [0, W/2+1) of `out`.
void forward_columns(const PlanState& st, float* out, std::size_t ops, int c0, int cb,
                     const Scratch& s) {
  const int bins = st.half + 1;
  const int group = std::min(bins, std::max(1, kLaneBudget / cb));
  for (int k0 = 0; k0 < bins; k0 += group) {
    const int cols = std::min(group, bins - k0);
    const std::size_t lanes = static_cast<std::size_t>(cols) * static_cast<std::size_t>(cb);
    for (int y = 0; y < st.h; ++y) {
      for (int j = 0; j < cols; ++j) {
        const float* px = out + pixel(y, k0 + j, 2 * bins, ops) + c0;
        const std::size_t at =
            static_cast<std::size_t>(y) * lanes + static_cast<std::size_t>(j) * cb;
        copy_lanes(cb, px, s.a.re + at);
        copy_lanes(cb, px + static_cast<std::size_t>(bins) * ops, s.a.im + at);
      }
    }
    const SplitView f = detail::run_complex_fft(st.col, lanes, s.a, s.b);
    for (int y = 0; y < st.h; ++y) {
      for (int j = 0; j < cols; ++j) {
        float* px = out + pixel(y, k0 + j, 2 * bins, ops) + c0;
        const std::size_t at =
            static_cast<std::size_t>(y) * lanes + static_cast<std::size_t>(j) * cb;
        copy_lanes(cb, f.re + at, px);
        copy_lanes(cb, f.im + at, px + static_cast<std::size_t>(bins) * ops);
      }
    }
  }
}

// Inverse complex FFT over H of each spectrum column of `in`, packed into the rows of `out`:
// pixel 0 = Re Y0, pixel 1 = Re Y[W/2], pixels 2k, 2k+1 = Y[k]. The imaginary parts of bins 0
// and W/2 are dropped here because the complex-to-real step ignores them.
void inverse_columns(const PlanState& st, const float* in, std::size_t ips, float* out,
                     std::size_t ops, int c0, int cb, const Scratch& s) {
  const int half = st.half;
  const int bins = half + 1;
  const int group = std::min(bins, std::max(1, kLaneBudget / cb));
  for (int k0 = 0; k0 < bins; k0 += group) {
    const int cols = std::min(group, bins - k0);
    const std::size_t lanes = static_cast<std::size_t>(cols) * static_cast<std::size_t>(cb);
    // Swapping re and im on the way in and out turns the forward FFT into the inverse.
    for (int y = 0; y < st.h; ++y) {
      for (int j = 0; j < cols; ++j) {
        const float* px = in + pixel(y, k0 + j, 2 * bins, ips) + c0;
        const std::size_t at =
            static_cast<std::size_t>(y) * lanes + static_cast<std::size_t>(j) * cb;
        copy_lanes(cb, px, s.a.im + at);
        copy_lanes(cb, px + static_cast<std::size_t>(bins) * ips, s.a.re + at);
      }
    }
    const SplitView f = detail::run_complex_fft(st.col, lanes, s.a, s.b);
    for (int y = 0; y < st.h; ++y) {
      for (int j = 0; j < cols; ++j) {
        const int k = k0 + j;
        const std::size_t at =
            static_cast<std::size_t>(y) * lanes + static_cast<std::size_t>(j) * cb;
        if (k == 0 || k == half) {
          copy_lanes(cb, f.im + at, out + pixel(y, k == 0 ? 0 : 1, st.w, ops) + c0);
        } else {
          copy_lanes(cb, f.im + at, out + pixel(y, 2 * k, st.w, ops) + c0);
          copy_lanes(cb, f.re + at, out + pixel(y, 2 * k + 1, st.w, ops) + c0);
        }
      }
    }
  }
}

// Complex-to-real over W of the packed rows of `out`, in place, scaled by 1 / (H W).
void inverse_rows(const PlanState& st, float* out, std::size_t ops, int c0, int cb,
                  const Scratch& s) {
  const int half = st.half;
  const float scale = static_cast<float>(1.0 / (static_cast<double>(st.h) * st.w));
  const int group = std::min(st.h, std::max(1, kLaneBudget / cb));
  for (int r0 = 0; r0 < st.h; r0 += group) {
    const int rows = std::min(group, st.h - r0);
    const std::size_t lanes = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cb);
    for (int r = 0; r < rows; ++r) {
      const std::size_t lane0 = static_cast<std::size_t>(r) * cb;
      const float* row = out + pixel(r0 + r, 0, st.w, ops) + c0;
      // The FFT input is stored re/im-swapped, as in inverse_columns.
      detail::split_inverse_dc(cb, row, row + ops, scale, s.a.im + lane0, s.a.re + lane0);
      for (int k = 1; k < half; ++k) {
        const std::size_t at = static_cast<std::size_t>(k) * lanes + lane0;
        const float* xk = row + static_cast<std::size_t>(2 * k) * ops;
        const float* xb = row + static_cast<std::size_t>(2 * (half - k)) * ops;
        detail::split_inverse(cb, xk, xk + ops, xb, xb + ops, st.split_re[k], st.split_im[k], scale,
                              s.a.im + at, s.a.re + at);
      }
    }
    const SplitView z = detail::run_complex_fft(st.row, lanes, s.a, s.b);
    for (int n = 0; n < half; ++n) {
      for (int r = 0; r < rows; ++r) {
        const std::size_t at =
            static_cast<std::size_t>(n) * lanes + static_cast<std::size_t>(r) * cb;
        float* px = out + pixel(r0 + r, 2 * n, st.w, ops) + c0;
        copy_lanes(cb, z.im + at, px);
        copy_lanes(cb, z.re + at, px + ops);
      }
    }
  }
}

}  // namespace

std::size_t Rfft2Plan::persistent_bytes(int h, int w) {
  if (!validate(h, w).is_ok()) return 0;
  SpanCarver carver;
  lay_out(h, w, carver);
  return carver.used();
}

std::size_t Rfft2Plan::scratch_bytes(int h, int w, int channels) {
  if (!validate(h, w).is_ok() || channels < 1) return 0;
  SpanCarver carver;
  carve_scratch(carver, h, w, channels);
  return carver.used();
}

Status Rfft2Plan::init(int h, int w, std::span<std::byte> persistent) {
  PANONAV_RETURN_IF_ERROR(validate(h, w));
  const std::size_t need = persistent_bytes(h, w);
  if (persistent.size() < need) {
    return resource_exhausted("rfft2: persistent storage of " + std::to_string(persistent.size()) +
                              " bytes, an H=" + std::to_string(h) + " W=" + std::to_string(w) +
                              " plan needs " + std::to_string(need));
  }
  if (!detail::is_aligned(persistent.data())) {
    return invalid_argument("rfft2: persistent storage must be 64-byte aligned");
  }
  SpanCarver carver(persistent);
  const PlanState* st = lay_out(h, w, carver);
  if (st == nullptr) return internal_error("rfft2: plan layout does not fit its own size");
  h_ = h;
  w_ = w;
  state_ = st;
  return Status::ok();
}

void Rfft2Plan::forward(const float* in, std::size_t in_pixel_stride, float* out,
                        std::size_t out_pixel_stride, int c_begin, int c_end,
                        std::span<std::byte> scratch) const {
  if (c_end <= c_begin) return;
  const PlanState& st = checked_state(state_);
  const Scratch s = checked_scratch(scratch, st, c_end - c_begin);
  for (int c0 = c_begin; c0 < c_end; c0 += kLaneBudget) {
    const int cb = std::min(kLaneBudget, c_end - c0);
    forward_rows(st, in, in_pixel_stride, out, out_pixel_stride, c0, cb, s);
    if (st.h > 1) forward_columns(st, out, out_pixel_stride, c0, cb, s);
  }
}

void Rfft2Plan::inverse(const float* in, std::size_t in_pixel_stride, float* out,
                        std::size_t out_pixel_stride, int c_begin, int c_end,
                        std::span<std::byte> scratch) const {
  if (c_end <= c_begin) return;
  const PlanState& st = checked_state(state_);
  const Scratch s = checked_scratch(scratch, st, c_end - c_begin);
  for (int c0 = c_begin; c0 < c_end; c0 += kLaneBudget) {
    const int cb = std::min(kLaneBudget, c_end - c0);
    inverse_columns(st, in, in_pixel_stride, out, out_pixel_stride, c0, cb, s);
    inverse_rows(st, out, out_pixel_stride, c0, cb, s);
  }
}

}  // namespace panonav::fft
