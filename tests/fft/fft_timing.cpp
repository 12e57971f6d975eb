// SPDX-License-Identifier: Apache-2.0
// Single-thread forward + inverse time: fft_timing [channels] [repeats] [H W]; without H W it
// runs the network's sizes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "fft/rfft2.hpp"

namespace {

struct Size {
  int h;
  int w;
};

struct Timing {
  double median_ms;
  double min_ms;
};

Timing time_size(Size s, int channels, int repeats) {
  using panonav::AlignedBuffer;
  using panonav::fft::Rfft2Plan;
  AlignedBuffer storage(Rfft2Plan::persistent_bytes(s.h, s.w));
  AlignedBuffer scratch(Rfft2Plan::scratch_bytes(s.h, s.w, channels));
  Rfft2Plan plan;
  if (!plan.init(s.h, s.w, storage.span()).is_ok()) std::abort();
  const std::size_t c = static_cast<std::size_t>(channels);
  AlignedBuffer in(static_cast<std::size_t>(s.h) * s.w * c * sizeof(float));
  AlignedBuffer spec(static_cast<std::size_t>(s.h) * plan.spectrum_width() * c * sizeof(float));
  AlignedBuffer out(in.size());
  auto* x = reinterpret_cast<float*>(in.data());
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (std::size_t i = 0; i < in.size() / sizeof(float); ++i) x[i] = u(rng);
  auto* y = reinterpret_cast<float*>(spec.data());
  auto* z = reinterpret_cast<float*>(out.data());
  std::vector<double> ms;
  for (int r = 0; r < repeats + 2; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    plan.forward(x, c, y, c, 0, channels, scratch.span());
    plan.inverse(y, c, z, c, 0, channels, scratch.span());
    const auto t1 = std::chrono::steady_clock::now();
    if (r >= 2) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms.front()};
}

}  // namespace

int main(int argc, char** argv) {
  const int channels = argc > 1 ? std::atoi(argv[1]) : 64;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 20;
  std::vector<Size> sizes = {{8, 16}, {16, 32}, {32, 64}, {64, 128}, {128, 256}, {256, 512}};
  if (argc > 4) sizes = {Size{std::atoi(argv[3]), std::atoi(argv[4])}};
  for (Size s : sizes) {
    const Timing t = time_size(s, channels, repeats);
    std::printf("%4d x %-4d  C=%d  forward+inverse: median %.3f ms, min %.3f ms\n", s.h, s.w,
                channels, t.median_ms, t.min_ms);
  }
  return 0;
}
