// SPDX-License-Identifier: Apache-2.0
// Times the packed fp32 convolution on the layer shapes that carry FreDSNet's cost, for every
// usable ISA and 1 and 2 threads, and prints time, GMAC/s and the share of the FMA peak: both
// the 32 GMAC/s per core given in TARGETS.md and the peak this run measures itself with a
// register-only FMA loop (the two differ on CPUs with full-width 512-bit FMA units).
//
// The machines are shared: besides wall time (median and best) it reports throughput per CPU
// second (process CPU time; idle workers block, they do not spin), which time slices taken by
// other processes do not dilute, against a peak measured the same way.
//
// Usage: f32_conv2d_bench [--isa=NAME] [--ukernel=NAME] [--filter=SUBSTRING] [--threads=N]
//                         [--min-time=SECONDS] [--shape=H,W,CIN,COUT,K,STRIDE,zero|circ]
// --shape times that one layer instead of the list; --ukernel forces a micro-kernel.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <time.h>  // clock_gettime (POSIX)

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "kernels/conv2d.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/f32_conv2d.hpp"

namespace panonav::kernels {
namespace {

constexpr double kStatedPeakPerCore = 32.0;  // GMAC/s, TARGETS.md

using Clock = std::chrono::steady_clock;

double cpu_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Layer {
  const char* name;
  Conv2dShape shape;
  Activation activation = Activation::kNone;
  ResidualMode residual_mode = ResidualMode::kNone;
};

Conv2dShape shape(int h, int w, int cin, int cout, int k, int stride, Padding padding) {
  Conv2dShape s;
  s.in_h = h;
  s.in_w = w;
  s.cin = cin;
  s.cout = cout;
  s.kh = s.kw = k;
  s.stride = stride;
  s.pad = k / 2;
  s.padding = padding;
  s.out_h = (h + 2 * s.pad - k) / stride + 1;
  s.out_w = (w + 2 * s.pad - k) / stride + 1;
  return s;
}

// Sizes at the published 256 x 512 input (input sizes given; H x W x C).
std::vector<Layer> layers() {
  const Padding z = Padding::kZero, c = Padding::kCircular;
  return {
      {"3x3 64x128 128->128 zero (FB1)", shape(64, 128, 128, 128, 3, 1, z), Activation::kPrelu,
       ResidualMode::kAfterActivation},
      {"3x3 32x64 256->256 zero (FB2)", shape(32, 64, 256, 256, 3, 1, z)},
      {"3x3 16x32 512->512 zero (FB3)", shape(16, 32, 512, 512, 3, 1, z)},
      {"3x3 8x16 1024->1024 zero (FB4)", shape(8, 16, 1024, 1024, 3, 1, z)},
      {"3x3 64x128 64->64 circ (WConv)", shape(64, 128, 64, 64, 3, 1, c), Activation::kPrelu},
      {"1x1 64x128 64->256 (res1)", shape(64, 128, 64, 256, 1, 1, z)},
      {"1x1 64x128 256->64 (res1)", shape(64, 128, 256, 64, 1, 1, z), Activation::kRelu},
      {"1x1 8x16 2048->512 (res4)", shape(8, 16, 2048, 512, 1, 1, z)},
      {"1x1 8x16 2048->1024 (convB4)", shape(8, 16, 2048, 1024, 1, 1, z)},
      {"1x1 8x16 512->2048 (res4)", shape(8, 16, 512, 2048, 1, 1, z), Activation::kNone,
       ResidualMode::kBeforeActivation},
      {"7x7/2 256x512 3->64 zero (stem)", shape(256, 512, 3, 64, 7, 2, z), Activation::kRelu},
      {"3x3/2 64x128 128->128 zero (res2)", shape(64, 128, 128, 128, 3, 2, z)},
      {"1x1/2 64x128 256->512 (res2 down)", shape(64, 128, 256, 512, 1, 2, z)},
      {"3x3 256x512 16->16 circ (WConv d6)", shape(256, 512, 16, 16, 3, 1, c)},
      {"3x3 256x512 8->8 zero (FB d6)", shape(256, 512, 8, 8, 3, 1, z)},
      {"3x3 256x512 4->4 circ (head)", shape(256, 512, 4, 4, 3, 1, c)},
      {"3x3 256x512 128->14 circ (semantic)", shape(256, 512, 128, 14, 3, 1, c), Activation::kRelu},
      {"3x3 256x512 128->1 circ (depth)", shape(256, 512, 128, 1, 3, 1, c), Activation::kRelu},
  };
}

double macs_of(const Conv2dShape& s) {
  return static_cast<double>(s.out_h) * s.out_w * s.cout * s.kh * s.kw * s.cin;
}

#if defined(__x86_64__)
// 24 independent zmm (or 12 ymm) accumulators: enough to cover FMA latency on any current
// core, no memory traffic. Returns GMAC per CPU second of one core.
__attribute__((target("avx512f"))) double peak_avx512(double seconds) {
  long iters = 0;
  const double t0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  double elapsed = 0;
  do {
    for (int r = 0; r < 1000000; ++r) {
      __asm__ volatile(
#define PANONAV_FMA(n) "vfmadd231ps %%zmm30, %%zmm31, %%zmm" #n "\n\t"
          PANONAV_FMA(0) PANONAV_FMA(1) PANONAV_FMA(2) PANONAV_FMA(3) PANONAV_FMA(4) PANONAV_FMA(5)
              PANONAV_FMA(6) PANONAV_FMA(7) PANONAV_FMA(8) PANONAV_FMA(9) PANONAV_FMA(10)
                  PANONAV_FMA(11) PANONAV_FMA(12) PANONAV_FMA(13) PANONAV_FMA(14) PANONAV_FMA(15)
                      PANONAV_FMA(16) PANONAV_FMA(17) PANONAV_FMA(18) PANONAV_FMA(19)
                          PANONAV_FMA(20) PANONAV_FMA(21) PANONAV_FMA(22) PANONAV_FMA(23)
#undef PANONAV_FMA
                              ::
                                  : "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7",
                                    "xmm8", "xmm9", "xmm10", "xmm11", "xmm12", "xmm13", "xmm14",
                                    "xmm15", "xmm16", "xmm17", "xmm18", "xmm19", "xmm20", "xmm21",
                                    "xmm22", "xmm23");
    }
    iters += 1000000;
    elapsed = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - t0;
  } while (elapsed < seconds);
  return iters * 24.0 * 16.0 / elapsed / 1e9;
}

__attribute__((target("avx2,fma"))) double peak_avx2(double seconds) {
  long iters = 0;
  const double t0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  double elapsed = 0;
  do {
    for (int r = 0; r < 1000000; ++r) {
      __asm__ volatile(
#define PANONAV_FMA(n) "vfmadd231ps %%ymm14, %%ymm15, %%ymm" #n "\n\t"
          PANONAV_FMA(0) PANONAV_FMA(1) PANONAV_FMA(2) PANONAV_FMA(3) PANONAV_FMA(4) PANONAV_FMA(5)
              PANONAV_FMA(6) PANONAV_FMA(7) PANONAV_FMA(8) PANONAV_FMA(9) PANONAV_FMA(10)
                  PANONAV_FMA(11)
#undef PANONAV_FMA
                      ::
                          : "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8",
                            "xmm9", "xmm10", "xmm11");
    }
    iters += 1000000;
    elapsed = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - t0;
  } while (elapsed < seconds);
  return iters * 12.0 * 8.0 / elapsed / 1e9;
}
#endif

// The best of several short runs: a time slice lost to another process, or a clock that has
// not ramped up yet, only ever lowers a run.
double measured_peak() {
  double best = 0.0;
  for (int r = 0; r < 8; ++r) {
#if defined(__x86_64__)
    if (isa_usable(Isa::kAvx512)) {
      best = std::max(best, peak_avx512(0.05));
    } else if (isa_usable(Isa::kAvx2)) {
      best = std::max(best, peak_avx2(0.05));
    }
#endif
  }
  return best;
}

struct Options {
  std::string isa;
  std::string ukernel;
  std::vector<Layer> custom;
  std::string filter;
  int max_threads = 2;
  double min_time = 0.3;
};

void fill(float* v, std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i) v[i] = u(rng);
}

int run(const Options& opt) {
  const double peak = measured_peak();
  std::printf("# fp32 conv2d, packed path. Stated peak %.0f GMAC/s per core (TARGETS.md)",
              kStatedPeakPerCore);
  if (peak > 0) {
    std::printf("; measured register-only FMA peak %.1f GMAC per CPU second", peak);
  }
  std::printf(
      ".\n# GMAC/s from the best wall time; %%stated = that / (threads x 32). GMAC/cpu-s from "
      "process CPU time (median rep); %%peak = that / measured peak.\n");
  std::printf("%-36s %-7s %-34s %3s %9s %9s %8s %7s %10s %6s\n", "layer", "isa", "ukernel", "thr",
              "ms(med)", "ms(min)", "GMAC/s", "%stated", "GMAC/cpu-s", "%peak");
  std::mt19937 rng(1);
  for (const Layer& layer : opt.custom.empty() ? layers() : opt.custom) {
    if (!opt.filter.empty() && std::string(layer.name).find(opt.filter) == std::string::npos) {
      continue;
    }
    const Conv2dShape& s = layer.shape;
    // Activations 64-byte aligned, as the engine's arena places them.
    const std::size_t in_n = static_cast<std::size_t>(s.in_h) * s.in_w * s.cin;
    const std::size_t out_n = static_cast<std::size_t>(s.out_h) * s.out_w * s.cout;
    AlignedBuffer in_buf(in_n * sizeof(float)), out_buf(out_n * sizeof(float));
    AlignedBuffer res_buf(out_n * sizeof(float));
    float* in = reinterpret_cast<float*>(in_buf.data());
    float* out = reinterpret_cast<float*>(out_buf.data());
    float* residual = reinterpret_cast<float*>(res_buf.data());
    std::vector<float> weights(static_cast<std::size_t>(s.cout) * s.kh * s.kw * s.cin);
    std::vector<float> bias(s.cout), slopes(s.cout);
    fill(in, in_n, rng);
    fill(residual, out_n, rng);
    fill(weights.data(), weights.size(), rng);
    fill(bias.data(), bias.size(), rng);
    fill(slopes.data(), slopes.size(), rng);
    Conv2dParams params;
    params.shape = s;
    params.weights = weights.data();
    params.bias = bias.data();
    params.activation = layer.activation;
    params.prelu_slopes = slopes.data();
    params.residual_mode = layer.residual_mode;
    Conv2dArgs args;
    args.in = in;
    args.in_pixel_stride = s.cin;
    args.out = out;
    args.out_pixel_stride = s.cout;
    args.residual = residual;
    args.residual_pixel_stride = s.cout;
    args.residual_scale = 0.5f;
    const double macs = macs_of(s);

    for (Isa isa : usable_isas()) {
      if (!opt.isa.empty() && opt.isa != isa_name(isa)) continue;
      const F32Conv2dUkernel* k = f32_conv2d_choose(s, isa);
      if (!opt.ukernel.empty()) {
        k = nullptr;
        for (const F32Conv2dUkernel& u : f32_conv2d_ukernels()) {
          if (u.isa == isa && opt.ukernel == u.name) k = &u;
        }
        if (k == nullptr) continue;
      }
      AlignedBuffer packed_buf(f32_conv2d_packed_bytes(s, *k));
      PackedConv2d packed;
      Status st = f32_conv2d_pack(params, *k, packed_buf.span(), &packed);
      if (st.is_ok()) st = f32_conv2d_check_args(packed, args);
      if (!st.is_ok()) {
        std::printf("%s: %s\n", layer.name, st.to_string().c_str());
        return 1;
      }
      for (int threads = 1; threads <= opt.max_threads; ++threads) {
        ThreadPool pool(threads);
        const F32Conv2dTasks tasks = f32_conv2d_tasks(packed, threads);
        const std::size_t sb = f32_conv2d_scratch_bytes(packed);
        AlignedBuffer scratch(sb * threads);
        auto once = [&] {
          pool.run(tasks.count(), [&](int t, int w) {
            f32_conv2d_run(packed, args, tasks, t, scratch.data() + sb * w);
          });
        };
        once();  // warm caches, fault in pages
        std::vector<double> times, cpu_times;
        const auto start = Clock::now();
        while (times.size() < 3 ||
               (std::chrono::duration<double>(Clock::now() - start).count() < opt.min_time &&
                times.size() < 1000)) {
          const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
          const auto t0 = Clock::now();
          once();
          times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
          cpu_times.push_back(cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0);
        }
        std::sort(times.begin(), times.end());
        std::sort(cpu_times.begin(), cpu_times.end());
        const double best = times.front();
        const double gmacs = macs / best / 1e9;
        const double cpu_gmacs = macs / cpu_times[cpu_times.size() / 2] / 1e9;
        std::printf("%-36s %-7s %-34s %3d %9.3f %9.3f %8.1f %6.0f%% %10.1f ", layer.name,
                    isa_name(isa), k->name, threads, times[times.size() / 2] * 1e3, best * 1e3,
                    gmacs, 100.0 * gmacs / (kStatedPeakPerCore * threads), cpu_gmacs);
        if (peak > 0) {
          std::printf("%5.0f%%\n", 100.0 * cpu_gmacs / peak);
        } else {
          std::printf("%6s\n", "-");
        }
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace panonav::kernels

int main(int argc, char** argv) {
  panonav::kernels::Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--isa=", 0) == 0) {
      opt.isa = a.substr(6);
    } else if (a.rfind("--filter=", 0) == 0) {
      opt.filter = a.substr(9);
    } else if (a.rfind("--threads=", 0) == 0) {
      opt.max_threads = std::max(1, std::atoi(a.substr(10).c_str()));
    } else if (a.rfind("--ukernel=", 0) == 0) {
      opt.ukernel = a.substr(10);
    } else if (a.rfind("--shape=", 0) == 0) {
      int v[6] = {};
      char pad[8] = {};
      if (std::sscanf(a.c_str() + 8, "%d,%d,%d,%d,%d,%d,%7s", &v[0], &v[1], &v[2], &v[3], &v[4],
                      &v[5], pad) != 7) {
        std::fprintf(stderr, "--shape=H,W,CIN,COUT,K,STRIDE,zero|circ\n");
        return 2;
      }
      static std::string name;
      name = a.substr(8);
      opt.custom.push_back(
          {name.c_str(), panonav::kernels::shape(v[0], v[1], v[2], v[3], v[4], v[5],
                                                 std::strcmp(pad, "circ") == 0
                                                     ? panonav::kernels::Padding::kCircular
                                                     : panonav::kernels::Padding::kZero)});
    } else if (a.rfind("--min-time=", 0) == 0) {
      opt.min_time = std::atof(a.substr(11).c_str());
    } else {
      std::fprintf(stderr,
                   "usage: %s [--isa=scalar|avx2|avx512|neon] [--ukernel=NAME] [--filter=TEXT] "
                   "[--threads=N] [--min-time=SECONDS] [--shape=H,W,CIN,COUT,K,STRIDE,zero|circ]\n",
                   argv[0]);
      return 2;
    }
  }
  return panonav::kernels::run(opt);
}
