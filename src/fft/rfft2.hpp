// SPDX-License-Identifier: Apache-2.0
// Real 2-D FFT over H x W, batched across the channels of an NHWC tensor, with torch's
// "backward" normalisation (forward unscaled, inverse divided by H*W). Any H >= 1 and any even
// W >= 2. The spectrum is stored the way FreDSNet consumes it: a real NHWC tensor of shape
// H x 2*Wf x C with Wf = W/2 + 1, real parts in columns [0, Wf) and imaginary parts in
// columns [Wf, 2*Wf).
//
// Memory: the plan is a small handle onto `persistent`, which must outlive it (copies share
// it). `persistent` must be 64-byte aligned; `scratch` may have any alignment, but 64 bytes
// keeps the vector loads aligned. A scratch smaller than scratch_bytes(h, w, c_end - c_begin)
// is a contract violation and aborts (instead of writing out of bounds), as does calling
// forward() or inverse() before a successful init().
// Views: pixel (y, x) of a view starts at base + (y * width + x) * pixel_stride, channel c at
// + c; rows are dense. `in` and `out` must not overlap. forward() uses `out` as its
// intermediate, so only the channels [c_begin, c_end) of `out` are written, and nothing else.
#pragma once

#include <cstddef>
#include <span>

#include "panonav/status.hpp"

namespace panonav::fft {

class Rfft2Plan {
 public:
  // Persistent storage (twiddles, factorisations) for an H x W plan, in bytes.
  static std::size_t persistent_bytes(int h, int w);
  // Scratch one caller needs to transform up to `channels` channels in one call, in bytes.
  // Both return 0 for sizes init() would reject.
  static std::size_t scratch_bytes(int h, int w, int channels);

  // Builds the plan inside `persistent` (at least persistent_bytes(h, w), 64-byte aligned).
  // No heap allocation. Fails with InvalidArgument for odd W, non-positive sizes, sizes above
  // 2^20 or a misaligned span, and with ResourceExhausted for a span that is too small.
  Status init(int h, int w, std::span<std::byte> persistent);

  int height() const { return h_; }
  int width() const { return w_; }
  int spectrum_width() const { return 2 * (w_ / 2 + 1); }

  // in: H x W view (pixel stride in floats); out: H x 2*Wf view. Channels [c_begin, c_end).
  // Allocation-free, thread-safe for disjoint channel ranges with separate scratch.
  void forward(const float* in, std::size_t in_pixel_stride, float* out,
               std::size_t out_pixel_stride, int c_begin, int c_end,
               std::span<std::byte> scratch) const;

  // in: H x 2*Wf spectrum view; out: H x W. torch.fft.irfft2 semantics: inverse complex FFT
  // over H, then complex-to-real over W ignoring the imaginary parts of bins 0 and W/2;
  // divides by H*W.
  void inverse(const float* in, std::size_t in_pixel_stride, float* out,
               std::size_t out_pixel_stride, int c_begin, int c_end,
               std::span<std::byte> scratch) const;

 private:
  int h_ = 0;
  int w_ = 0;
  // Implementation-defined pointers into the persistent storage.
  const void* state_ = nullptr;
};

}  // namespace panonav::fft
