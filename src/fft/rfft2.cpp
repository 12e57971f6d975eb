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
#include <string>

#include "fft/complex_fft.hpp"
#include "fft/rfft2_blocks.hpp"
#include "fft/rfft_split.hpp"
#include "fft/span_carver.hpp"

namespace panonav::fft {
namespace {

using detail::ComplexFftPlan;
using detail::copy_lanes;
using detail::kLaneBudget;
using detail::pixel;
using detail::SpanCarver;
using detail::SplitView;
using Scratch = detail::SplitScratch<SplitView>;

constexpr const char* kPlanName = "rfft2";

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

PlanState* lay_out(int h, int w, SpanCarver& carver) {
  return detail::lay_out_plan<PlanState, float>(h, w, carver, detail::build_complex_fft,
                                                detail::unit_root);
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

// The complex FFT over H of every spectrum column: in place (forward), or into the packed rows
// of `out` (inverse, the forward FFT with re and im swapped).
template <bool kInverse>
void columns(const PlanState& st, const float* in, std::size_t ips, float* out, std::size_t ops,
             int c0, int cb, const Scratch& s) {
  detail::column_pass<kInverse, kInverse>(st.h, st.w, in, ips, out, ops, c0, cb, s,
                                          [&](std::size_t lanes, SplitView a, SplitView b) {
                                            return detail::run_complex_fft(st.col, lanes, a, b);
                                          });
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
      // The FFT input is stored re/im-swapped, as in the inverse columns pass.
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
  detail::carve_split_scratch<SplitView>(carver, h, w, channels);
  return carver.used();
}

Status Rfft2Plan::init(int h, int w, std::span<std::byte> persistent) {
  PANONAV_RETURN_IF_ERROR(validate(h, w));
  PANONAV_RETURN_IF_ERROR(
      detail::check_persistent(persistent, persistent_bytes(h, w), h, w, kPlanName));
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
  detail::run_channel_blocks<PlanState, SplitView>(
      state_, scratch, c_begin, c_end, kPlanName,
      [&](const PlanState& st, const Scratch& s, int c0, int cb) {
        forward_rows(st, in, in_pixel_stride, out, out_pixel_stride, c0, cb, s);
        if (st.h > 1) columns<false>(st, out, out_pixel_stride, out, out_pixel_stride, c0, cb, s);
      });
}

void Rfft2Plan::inverse(const float* in, std::size_t in_pixel_stride, float* out,
                        std::size_t out_pixel_stride, int c_begin, int c_end,
                        std::span<std::byte> scratch) const {
  detail::run_channel_blocks<PlanState, SplitView>(
      state_, scratch, c_begin, c_end, kPlanName,
      [&](const PlanState& st, const Scratch& s, int c0, int cb) {
        columns<true>(st, in, in_pixel_stride, out, out_pixel_stride, c0, cb, s);
        inverse_rows(st, out, out_pixel_stride, c0, cb, s);
      });
}

}  // namespace panonav::fft
