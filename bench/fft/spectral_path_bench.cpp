// SPDX-License-Identifier: Apache-2.0
// Time per Spectra block of the two int8 spectral paths (docs/QUANTISATION.md, "The spectral
// path: float island vs integer"), at FreDSNet-Lite's block sizes for a 256x128 and a 512x256
// input, 1 and 2 threads:
//   island:  int8 a -> dequantise -> fp32 rfft2 -> fp32 1x1 midConv + PReLU -> fp32 irfft2 ->
//            r + a requantised to int8;
//   integer: int8 a -> FixedRfft2Plan::forward -> spectral_s8_mid_conv -> ::inverse ->
//            spectral_s8_output.
// Each step is one parallel_for over the pool (channels for the transforms, rows or pixels for
// the rest), as an engine runs operators. Random data and weights: the time does not depend on
// the values. Prints the median of --repeats runs in microseconds, and the transforms alone.
//
//   spectral_path_bench [repeats]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "spectral_study/fixed_rfft2.hpp"
#include "fft/rfft2.hpp"
#include "spectral_study/spectral_s8.hpp"

namespace {

using panonav::AlignedBuffer;
using panonav::ThreadPool;
using panonav::fft::FixedRfft2Plan;
using panonav::fft::Rfft2Plan;
using panonav::fft::SpectralS8Params;

struct Shape {
  int h;
  int w;
  int m;
};

template <typename T>
T* as(AlignedBuffer& b) {
  return reinterpret_cast<T*>(b.data());
}

struct Range {
  int begin;
  int end;
};

Range share(int n, int task, int tasks) {
  return {static_cast<int>(static_cast<long long>(n) * task / tasks),
          static_cast<int>(static_cast<long long>(n) * (task + 1) / tasks)};
}

struct Result {
  double block_us;
  double fft_us;
};

template <typename F>
double median_us(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats + 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    if (r >= 3) t.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

struct Block {
  Shape s;
  int bins;
  int wf2;
  std::size_t px;
  std::size_t spx;
  AlignedBuffer a8;
  AlignedBuffer out8;
  // island
  AlignedBuffer fstore, fa, fspec, fmid, fr, fw, fb, fslope;
  Rfft2Plan fplan;
  // integer
  AlignedBuffer istore, ispec, ig, ir, band, qmult, w8, bias, gmult;
  FixedRfft2Plan iplan;
  SpectralS8Params p;
  std::vector<AlignedBuffer> fscratch, iscratch;

  Block(Shape shape, int threads) : s(shape) {
    bins = s.w / 2 + 1;
    wf2 = 2 * bins;
    px = static_cast<std::size_t>(s.h) * s.w;
    spx = static_cast<std::size_t>(s.h) * wf2;
    const std::size_t m = static_cast<std::size_t>(s.m);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> u8(-128, 127);
    std::uniform_real_distribution<float> uf(-0.5f, 0.5f);
    a8 = AlignedBuffer(px * m);
    out8 = AlignedBuffer(px * m);
    for (std::size_t i = 0; i < px * m; ++i)
      as<std::int8_t>(a8)[i] = static_cast<std::int8_t>(u8(rng));

    fstore = AlignedBuffer(Rfft2Plan::persistent_bytes(s.h, s.w));
    if (!fplan.init(s.h, s.w, fstore.span()).is_ok()) std::abort();
    fa = AlignedBuffer(px * m * 4);
    fspec = AlignedBuffer(spx * m * 4);
    fmid = AlignedBuffer(spx * m * 4);
    fr = AlignedBuffer(px * m * 4);
    fw = AlignedBuffer(m * m * 4);
    fb = AlignedBuffer(m * 4);
    fslope = AlignedBuffer(m * 4);
    for (std::size_t i = 0; i < m * m; ++i) as<float>(fw)[i] = uf(rng);
    for (std::size_t i = 0; i < m; ++i) as<float>(fb)[i] = uf(rng);
    for (std::size_t i = 0; i < m; ++i) as<float>(fslope)[i] = 0.25f;

    istore = AlignedBuffer(FixedRfft2Plan::persistent_bytes(s.h, s.w));
    if (!iplan.init(s.h, s.w, istore.span()).is_ok()) std::abort();
    ispec = AlignedBuffer(spx * m * 4);
    ig = AlignedBuffer(spx * m * 4);
    ir = AlignedBuffer(px * m * 4);
    const int nb = 128;
    band = AlignedBuffer(static_cast<std::size_t>(s.h) * bins);
    for (std::size_t i = 0; i < band.size(); ++i)
      as<std::uint8_t>(band)[i] = static_cast<std::uint8_t>(i % nb);
    qmult = AlignedBuffer(2 * nb * 4);
    gmult = AlignedBuffer(4 * nb * m * 4);
    bias = AlignedBuffer(nb * m * 4);
    w8 = AlignedBuffer(m * m);
    for (int b = 0; b < nb; ++b) {
      as<std::int32_t>(qmult)[2 * b] = 1 << 30;
      as<std::int32_t>(qmult)[2 * b + 1] = 40;
      for (std::size_t o = 0; o < m; ++o) {
        as<std::int32_t>(bias)[b * m + o] = u8(rng);
        as<std::int32_t>(gmult)[(4 * b + 0) * m + o] = (1 << 30) + 12345;
        as<std::int32_t>(gmult)[(4 * b + 1) * m + o] = 20;
        as<std::int32_t>(gmult)[(4 * b + 2) * m + o] = (1 << 30) + 999;
        as<std::int32_t>(gmult)[(4 * b + 3) * m + o] = 22;
      }
    }
    for (std::size_t i = 0; i < m * m; ++i)
      as<std::int8_t>(w8)[i] = static_cast<std::int8_t>(u8(rng) / 2);
    p.h = s.h;
    p.bins = bins;
    p.cin = p.cout = s.m;
    p.band = as<std::uint8_t>(band);
    p.q_mult = as<std::int32_t>(qmult);
    p.weights = as<std::int8_t>(w8);
    p.bias = as<std::int32_t>(bias);
    p.g_mult = as<std::int32_t>(gmult);
    p.a_zero_point = -20;
    p.out_zero_point = 3;
    p.out_r_multiplier = 1 << 25;
    p.out_a_multiplier = 1 << 30;
    p.out_shift = 31;
    for (int t = 0; t < threads; ++t) {
      fscratch.emplace_back(Rfft2Plan::scratch_bytes(s.h, s.w, s.m));
      iscratch.emplace_back(FixedRfft2Plan::scratch_bytes(s.h, s.w, s.m));
    }
  }

  // Channel ranges for the transforms: as many tasks as threads, at least one channel each.
  int fft_tasks(const ThreadPool& pool) const { return std::min(pool.threads(), s.m); }

  void island_fft(ThreadPool& pool) {
    const int tasks = fft_tasks(pool);
    const std::size_t m = static_cast<std::size_t>(s.m);
    pool.run(tasks, [&](int t, int wk) {
      const Range c = share(s.m, t, tasks);
      fplan.forward(as<float>(fa), m, as<float>(fspec), m, c.begin, c.end, fscratch[wk].span());
    });
    pool.run(tasks, [&](int t, int wk) {
      const Range c = share(s.m, t, tasks);
      fplan.inverse(as<float>(fmid), m, as<float>(fr), m, c.begin, c.end, fscratch[wk].span());
    });
  }

  void island(ThreadPool& pool) {
    const int tp = pool.threads();
    const std::size_t m = static_cast<std::size_t>(s.m);
    const float sa = 0.02f, so = 0.03f;
    const int za = -20, zo = 3;
    const int tasks = fft_tasks(pool);
    pool.run(tp, [&](int t, int) {
      const Range r = share(static_cast<int>(px * m), t, tp);
      const std::int8_t* q = as<std::int8_t>(a8);
      float* x = as<float>(fa);
      for (int i = r.begin; i < r.end; ++i) x[i] = static_cast<float>(q[i] - za) * sa;
    });
    pool.run(tasks, [&](int t, int wk) {
      const Range c = share(s.m, t, tasks);
      fplan.forward(as<float>(fa), m, as<float>(fspec), m, c.begin, c.end, fscratch[wk].span());
    });
    pool.run(tp, [&](int t, int) {
      const Range r = share(static_cast<int>(spx), t, tp);
      const float* w = as<float>(fw);
      const float* b = as<float>(fb);
      const float* sl = as<float>(fslope);
      for (int i = r.begin; i < r.end; ++i) {
        const float* x = as<float>(fspec) + static_cast<std::size_t>(i) * m;
        float* y = as<float>(fmid) + static_cast<std::size_t>(i) * m;
        for (std::size_t o = 0; o < m; ++o) {
          float acc = b[o];
          for (std::size_t k = 0; k < m; ++k) acc += w[o * m + k] * x[k];
          y[o] = acc < 0.0f ? acc * sl[o] : acc;
        }
      }
    });
    pool.run(tasks, [&](int t, int wk) {
      const Range c = share(s.m, t, tasks);
      fplan.inverse(as<float>(fmid), m, as<float>(fr), m, c.begin, c.end, fscratch[wk].span());
    });
    pool.run(tp, [&](int t, int) {
      const Range r = share(static_cast<int>(px * m), t, tp);
      const float* x = as<float>(fr);
      const float* a = as<float>(fa);
      std::int8_t* o = as<std::int8_t>(out8);
      for (int i = r.begin; i < r.end; ++i) {
        const float v = std::round((x[i] + a[i]) / so) + static_cast<float>(zo);
        o[i] = static_cast<std::int8_t>(std::clamp(v, -128.0f, 127.0f));
      }
    });
  }

  void integer_fft(ThreadPool& pool) {
    const int tasks = fft_tasks(pool);
    const std::size_t m = static_cast<std::size_t>(s.m);
    pool.run(tasks, [&](int t, int wk) {
      const Range c = share(s.m, t, tasks);
      iplan.forward(as<std::int8_t>(a8), m, -20, as<std::int32_t>(ispec), m, c.begin, c.end,
                    iscratch[wk].span());
    });
    pool.run(tasks, [&](int t, int wk) {
      const Range c = share(s.m, t, tasks);
      iplan.inverse(as<std::int32_t>(ig), m, as<std::int32_t>(ir), m, c.begin, c.end,
                    iscratch[wk].span());
    });
  }

  void integer(ThreadPool& pool) {
    const int tp = pool.threads();
    const std::size_t m = static_cast<std::size_t>(s.m);
    const int tasks = fft_tasks(pool);
    pool.run(tasks, [&](int t, int wk) {
      const Range c = share(s.m, t, tasks);
      iplan.forward(as<std::int8_t>(a8), m, -20, as<std::int32_t>(ispec), m, c.begin, c.end,
                    iscratch[wk].span());
    });
    pool.run(std::min(tp, s.h), [&](int t, int) {
      const Range r = share(s.h, t, std::min(tp, s.h));
      panonav::fft::spectral_s8_mid_conv(p, as<std::int32_t>(ispec), m, as<std::int32_t>(ig), m,
                                         r.begin, r.end);
    });
    pool.run(tasks, [&](int t, int wk) {
      const Range c = share(s.m, t, tasks);
      iplan.inverse(as<std::int32_t>(ig), m, as<std::int32_t>(ir), m, c.begin, c.end,
                    iscratch[wk].span());
    });
    pool.run(tp, [&](int t, int) {
      const Range r = share(static_cast<int>(px), t, tp);
      panonav::fft::spectral_s8_output(p, as<std::int32_t>(ir), m, as<std::int8_t>(a8), m,
                                       as<std::int8_t>(out8), m, r.begin, r.end);
    });
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 200;
  // FreDSNet-Lite's Spectra blocks: feature maps at 1/4 .. 1/32 (encoder and decoder share
  // each size) and the decoder tail's 1/2 and 1/1; m = half the FastFC's global channels.
  const Shape lo[] = {{32, 64, 4}, {16, 32, 8},  {8, 16, 16},
                      {4, 8, 32},  {64, 128, 8}, {128, 256, 4}};
  std::printf("%-10s %-9s %3s %7s | %12s %12s %7s | %12s %12s\n", "input", "HxW", "m", "threads",
              "island us", "integer us", "int/isl", "isl FFTs us", "int FFTs us");
  for (int scale : {1, 2}) {
    for (const Shape& base : lo) {
      const Shape s{base.h * scale, base.w * scale, base.m};
      for (int threads : {1, 2}) {
        ThreadPool pool(threads);
        Block b(s, threads);
        const double isl = median_us(repeats, [&] { b.island(pool); });
        const double in = median_us(repeats, [&] { b.integer(pool); });
        const double islf = median_us(repeats, [&] { b.island_fft(pool); });
        const double inf = median_us(repeats, [&] { b.integer_fft(pool); });
        std::printf("%-10s %-9s %3d %7d | %12.1f %12.1f %7.2f | %12.1f %12.1f\n",
                    scale == 1 ? "256x128" : "512x256",
                    (std::to_string(s.h) + "x" + std::to_string(s.w)).c_str(), s.m, threads, isl,
                    in, in / isl, islf, inf);
      }
    }
  }
  return 0;
}
