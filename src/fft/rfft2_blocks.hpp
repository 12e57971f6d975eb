// SPDX-License-Identifier: Apache-2.0
// What the float (rfft2.cpp) and fixed-point (fixed_rfft2.cpp) real 2-D FFTs share, so that
// their memory contracts cannot drift apart: channels gathered into lanes of a bounded width,
// the two split scratch buffers carved the same way by the size query and by every call, the
// init() checks of the caller's persistent storage, the stops on contract violations, and the
// channel-block loop of forward() and inverse().
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <span>
#include <string>
#include <type_traits>

#include "fft/span_carver.hpp"
#include "panonav/status.hpp"

namespace panonav::fft::detail {

// Elements per gathered lane: a block of channels, times as many rows or columns as fit, so
// that even a 1- or 3-channel tensor gives the butterflies long contiguous runs.
inline constexpr int kLaneBudget = 64;

inline std::size_t lanes_bound(int channels, int count) {
  return static_cast<std::size_t>(
      std::min<long long>(kLaneBudget, static_cast<long long>(channels) * count));
}

// Pixel (y, x) of a view whose rows are `width` pixels of `stride` elements.
inline std::size_t pixel(int y, int x, int width, std::size_t stride) {
  return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
          static_cast<std::size_t>(x)) *
         stride;
}

// The persistent layout of an H x W plan, run once measuring and once for real: the State
// (placed first; fields h, w, half, col, row, split_re, split_im), the complex FFTs over H and
// W/2 (build(n, carver, fft) -> false when out of room) and the W/2 + 1 real/complex split
// roots exp(-2 pi i k / W) of type T (root(k, W, re, im)). Null when measuring or out of room.
template <typename State, typename T, typename Build, typename Root>
State* lay_out_plan(int h, int w, SpanCarver& carver, Build build, Root root) {
  State* placed = carver.take<State>(1);
  State measured;
  State& st = placed != nullptr ? *new (placed) State{} : measured;
  st.h = h;
  st.w = w;
  st.half = w / 2;
  if (!build(h, carver, st.col)) return nullptr;
  if (!build(st.half, carver, st.row)) return nullptr;
  const std::size_t bins = static_cast<std::size_t>(st.half) + 1;
  T* re = carver.take<T>(bins);
  T* im = carver.take<T>(bins);
  if (carver.measuring() || carver.overflowed()) return nullptr;
  for (std::size_t k = 0; k < bins; ++k) root(static_cast<std::int64_t>(k), w, re[k], im[k]);
  st.split_re = re;
  st.split_im = im;
  return placed;
}

// Split is a {T* re; T* im;} view; a and b are the ping-pong buffers of the complex FFTs.
template <typename Split>
struct SplitScratch {
  Split a;
  Split b;
};

// Room for the larger of the row pass (H x (W/2 + 1) gathered) and the column pass.
template <typename Split>
SplitScratch<Split> carve_split_scratch(SpanCarver& carver, int h, int w, int channels) {
  using T = std::remove_pointer_t<decltype(Split{}.re)>;
  const int half = w / 2;
  const std::size_t n = std::max(static_cast<std::size_t>(h) * lanes_bound(channels, half + 1),
                                 static_cast<std::size_t>(half) * lanes_bound(channels, h));
  SplitScratch<Split> s{};
  s.a.re = carver.take<T>(n);
  s.a.im = carver.take<T>(n);
  s.b.re = carver.take<T>(n);
  s.b.im = carver.take<T>(n);
  return s;
}

// Contract violations (no successful init, a scratch smaller than scratch_bytes) would
// otherwise be silent out-of-bounds accesses on the per-frame path; stopping loudly is the
// lesser evil.
[[noreturn]] inline void plan_not_initialised(const char* plan) {
  std::fprintf(stderr, "panonav %s: forward/inverse on a plan without a successful init()\n", plan);
  std::abort();
}

template <typename State>
const State& checked_state(const void* state, const char* plan) {
  if (state == nullptr) plan_not_initialised(plan);
  return *static_cast<const State*>(state);
}

template <typename Split>
SplitScratch<Split> checked_scratch(std::span<std::byte> scratch, int h, int w, int channels,
                                    const char* plan) {
  SpanCarver carver(scratch);
  SplitScratch<Split> s = carve_split_scratch<Split>(carver, h, w, channels);
  if (carver.overflowed()) {
    std::fprintf(stderr, "panonav %s: scratch of %zu bytes, needs %zu (see scratch_bytes)\n", plan,
                 scratch.size(), carver.used());
    std::abort();
  }
  return s;
}

// init()'s checks of the caller's persistent storage for an H x W plan of `need` bytes.
inline Status check_persistent(std::span<std::byte> persistent, std::size_t need, int h, int w,
                               const char* plan) {
  if (persistent.size() < need) {
    return resource_exhausted(std::string(plan) + ": persistent storage of " +
                              std::to_string(persistent.size()) +
                              " bytes, an H=" + std::to_string(h) + " W=" + std::to_string(w) +
                              " plan needs " + std::to_string(need));
  }
  if (!is_aligned(persistent.data())) {
    return invalid_argument(std::string(plan) + ": persistent storage must be 64-byte aligned");
  }
  return Status::ok();
}

// forward() and inverse(): the state and scratch checked, then channels [c_begin, c_end) in
// blocks of at most kLaneBudget, each through pass(state, scratch, c0, block_channels).
template <typename State, typename Split, typename Pass>
void run_channel_blocks(const void* state, std::span<std::byte> scratch, int c_begin, int c_end,
                        const char* plan, Pass&& pass) {
  if (c_end <= c_begin) return;
  const State& st = checked_state<State>(state, plan);
  const SplitScratch<Split> s = checked_scratch<Split>(scratch, st.h, st.w, c_end - c_begin, plan);
  for (int c0 = c_begin; c0 < c_end; c0 += kLaneBudget) {
    pass(st, s, c0, std::min(kLaneBudget, c_end - c0));
  }
}

template <typename T>
inline void copy_lanes(int n, const T* __restrict src, T* __restrict dst) {
  for (int c = 0; c < n; ++c) dst[c] = src[c];
}

// The column pass over H of spectrum columns [0, W/2 + 1) of channels [c0, c0 + cb): each group
// of columns is gathered into the lanes of s.a, transformed by fft(lanes, s.a, s.b) (which
// returns the split holding the result) and scattered back, either into the H x 2 (W/2 + 1)
// spectrum view `out` (which may be `in`) or, kPacked, into the rows of an H x W `out` as the
// complex-to-real step reads them: pixel 0 = Re Y0, 1 = Re Y[W/2], 2k and 2k + 1 = Y[k] (the
// imaginary parts of bins 0 and W/2, which that step ignores, are dropped). kSwap exchanges re
// and im on the way in and out, which turns a forward FFT into the inverse.
template <bool kPacked, bool kSwap, typename T, typename Split, typename Fft>
void column_pass(int h, int w, const T* in, std::size_t ips, T* out, std::size_t ops, int c0,
                 int cb, const SplitScratch<Split>& s, Fft&& fft) {
  const int half = w / 2;
  const int bins = half + 1;
  const std::size_t in_im = static_cast<std::size_t>(bins) * ips;
  const std::size_t out_im = static_cast<std::size_t>(bins) * ops;
  T* const gather_re = kSwap ? s.a.im : s.a.re;
  T* const gather_im = kSwap ? s.a.re : s.a.im;
  const int group = std::min(bins, std::max(1, kLaneBudget / cb));
  for (int k0 = 0; k0 < bins; k0 += group) {
    const int cols = std::min(group, bins - k0);
    const std::size_t lanes = static_cast<std::size_t>(cols) * static_cast<std::size_t>(cb);
    for (int y = 0; y < h; ++y) {
      for (int j = 0; j < cols; ++j) {
        const T* px = in + pixel(y, k0 + j, 2 * bins, ips) + c0;
        const std::size_t at =
            static_cast<std::size_t>(y) * lanes + static_cast<std::size_t>(j) * cb;
        copy_lanes(cb, px, gather_re + at);
        copy_lanes(cb, px + in_im, gather_im + at);
      }
    }
    const Split f = fft(lanes, s.a, s.b);
    const T* const re = kSwap ? f.im : f.re;
    const T* const im = kSwap ? f.re : f.im;
    for (int y = 0; y < h; ++y) {
      for (int j = 0; j < cols; ++j) {
        const int k = k0 + j;
        const std::size_t at =
            static_cast<std::size_t>(y) * lanes + static_cast<std::size_t>(j) * cb;
        if constexpr (kPacked) {
          if (k == 0 || k == half) {
            copy_lanes(cb, re + at, out + pixel(y, k == 0 ? 0 : 1, w, ops) + c0);
          } else {
            copy_lanes(cb, re + at, out + pixel(y, 2 * k, w, ops) + c0);
            copy_lanes(cb, im + at, out + pixel(y, 2 * k + 1, w, ops) + c0);
          }
        } else {
          T* px = out + pixel(y, k, 2 * bins, ops) + c0;
          copy_lanes(cb, re + at, px);
          copy_lanes(cb, im + at, px + out_im);
        }
      }
    }
  }
}

}  // namespace panonav::fft::detail
