// SPDX-License-Identifier: Apache-2.0
// Times the packed int8 convolution on FreDSNet's cost-carrying layer shapes at 1 and 2
// threads, next to the packed fp32 convolution on the same shapes, and against a vpdpbusd
// peak this run measures with a register-only loop (as f32_conv2d_bench does for FMA), all in
// one run. Prints time, GMAC/s (best wall time), GMAC per CPU second (median) and that as a
// share of the peak per core, so time slices lost to other processes do not dilute it.
//
// Usage: s8_conv2d_bench [--isa=NAME] [--ukernel=NAME] [--filter=SUBSTRING] [--threads=N]
//                        [--min-time=SECONDS]
// --isa picks the start-up ISA for both precisions (default: the best this CPU has).
#include <time.h>  // clock_gettime (POSIX)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "kernels/conv2d.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/f32_conv2d.hpp"
#include "kernels/s8_conv2d_packed.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {
namespace {

using Clock = std::chrono::steady_clock;

double cpu_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

#if defined(__x86_64__)
// 24 independent zmm accumulators of vpdpbusd (64 multiply-accumulates each), no memory
// traffic: enough chains to cover its latency on any current core. GMAC per CPU second.
__attribute__((target("avx512f,avx512vnni"))) double peak_vnni(double seconds) {
  long iters = 0;
  const double t0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  double elapsed = 0;
  do {
    for (int r = 0; r < 1000000; ++r) {
      __asm__ volatile(
#define PANONAV_DP(n) "vpdpbusd %%zmm30, %%zmm31, %%zmm" #n "\n\t"
          PANONAV_DP(0) PANONAV_DP(1) PANONAV_DP(2) PANONAV_DP(3) PANONAV_DP(4) PANONAV_DP(5)
              PANONAV_DP(6) PANONAV_DP(7) PANONAV_DP(8) PANONAV_DP(9) PANONAV_DP(10) PANONAV_DP(11)
                  PANONAV_DP(12) PANONAV_DP(13) PANONAV_DP(14) PANONAV_DP(15) PANONAV_DP(16)
                      PANONAV_DP(17) PANONAV_DP(18) PANONAV_DP(19) PANONAV_DP(20) PANONAV_DP(21)
                          PANONAV_DP(22) PANONAV_DP(23)
#undef PANONAV_DP
                              ::
                                  : "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7",
                                    "xmm8", "xmm9", "xmm10", "xmm11", "xmm12", "xmm13", "xmm14",
                                    "xmm15", "xmm16", "xmm17", "xmm18", "xmm19", "xmm20", "xmm21",
                                    "xmm22", "xmm23");
    }
    iters += 1000000;
    elapsed = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - t0;
  } while (elapsed < seconds);
  return iters * 24.0 * 64.0 / elapsed / 1e9;
}

// The same for fp32 FMA (16 MACs per zmm instruction), for the fp32 rows.
__attribute__((target("avx512f"))) double peak_fma(double seconds) {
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
#endif

// The best of several short runs: a lost time slice or a clock still ramping only lowers one.
double best_of(double (*fn)(double)) {
  double best = 0;
  for (int r = 0; r < 6; ++r) best = std::max(best, fn(0.03));
  return best;
}

struct Layer {
  const char* name;
  Conv2dShape shape;
  Activation activation = Activation::kNone;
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

// Sizes at the published 256 x 512 input (input sizes given; H x W x C), as f32_conv2d_bench.
std::vector<Layer> layers() {
  const Padding z = Padding::kZero, c = Padding::kCircular;
  return {
      {"3x3 64x128 128->128 zero (FB1)", shape(64, 128, 128, 128, 3, 1, z), Activation::kPrelu},
      {"3x3 32x64 256->256 zero (FB2)", shape(32, 64, 256, 256, 3, 1, z)},
      {"3x3 16x32 512->512 zero (FB3)", shape(16, 32, 512, 512, 3, 1, z)},
      {"3x3 8x16 1024->1024 zero (FB4)", shape(8, 16, 1024, 1024, 3, 1, z)},
      {"3x3 64x128 64->64 circ (WConv)", shape(64, 128, 64, 64, 3, 1, c), Activation::kPrelu},
      {"1x1 64x128 64->256 (res1)", shape(64, 128, 64, 256, 1, 1, z)},
      {"1x1 64x128 256->64 (res1)", shape(64, 128, 256, 64, 1, 1, z), Activation::kRelu},
      {"1x1 8x16 2048->512 (res4)", shape(8, 16, 2048, 512, 1, 1, z)},
      {"7x7/2 256x512 3->64 zero (stem)", shape(256, 512, 3, 64, 7, 2, z), Activation::kRelu},
      {"3x3/2 64x128 128->128 zero (res2)", shape(64, 128, 128, 128, 3, 2, z)},
      {"3x3 256x512 16->16 circ (WConv d6)", shape(256, 512, 16, 16, 3, 1, c)},
      {"3x3 256x512 128->14 circ (semantic)", shape(256, 512, 128, 14, 3, 1, c), Activation::kRelu},
  };
}

struct Options {
  std::string isa;
  std::string filter;
  std::string ukernel;  // forces this int8 micro-kernel
  int max_threads = 2;
  double min_time = 0.15;
};

struct Timing {
  double best = 0, median_cpu = 0;
};

// Times `run_all` (one whole convolution): warm once, then repeat for min_time.
Timing time_it(const std::function<void()>& run_all, double min_time) {
  run_all();
  std::vector<double> times, cpu;
  const auto start = Clock::now();
  while (times.size() < 3 ||
         (std::chrono::duration<double>(Clock::now() - start).count() < min_time &&
          times.size() < 1000)) {
    const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
    const auto t0 = Clock::now();
    run_all();
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    cpu.push_back(cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0);
  }
  std::sort(times.begin(), times.end());
  std::sort(cpu.begin(), cpu.end());
  return {times.front(), cpu[cpu.size() / 2]};
}

int run(const Options& opt) {
  Isa isa = best_isa();
  if (!opt.isa.empty()) {
    Result<Isa> parsed = parse_isa(opt.isa);
    if (!parsed || !isa_usable(*parsed)) {
      std::fprintf(stderr, "--isa=%s: not usable here\n", opt.isa.c_str());
      return 2;
    }
    isa = *parsed;
  }
  double dp_peak = 0, fma_peak = 0;
#if defined(__x86_64__)
  if (isa_extension_usable(IsaExtension::kAvx512Vnni)) dp_peak = best_of(peak_vnni);
  if (isa_usable(Isa::kAvx512)) fma_peak = best_of(peak_fma);
#endif
  std::printf(
      "# int8 vs fp32 packed conv2d, ISA %s. Register-only peaks per core (GMAC per CPU "
      "second): vpdpbusd %.1f, fp32 FMA %.1f.\n",
      isa_name(isa), dp_peak, fma_peak);
  std::printf(
      "# GMAC/s from the best wall time; GMAC/cpu-s from process CPU time (median); "
      "%%peak = GMAC/cpu-s / that precision's peak per core.\n");
  std::printf("%-36s %-4s %-38s %3s %8s %8s %10s %6s\n", "layer", "prec", "ukernel", "thr",
              "ms(min)", "GMAC/s", "GMAC/cpu-s", "%peak");
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> byte(-128, 127);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (const Layer& layer : layers()) {
    if (!opt.filter.empty() && std::string(layer.name).find(opt.filter) == std::string::npos) {
      continue;
    }
    const Conv2dShape& s = layer.shape;
    const std::size_t in_n = static_cast<std::size_t>(s.in_h) * s.in_w * s.cin;
    const std::size_t out_n = static_cast<std::size_t>(s.out_h) * s.out_w * s.cout;
    const std::size_t w_n = static_cast<std::size_t>(s.cout) * s.kh * s.kw * s.cin;
    const double macs = static_cast<double>(out_n) * s.kh * s.kw * s.cin;

    // fp32: activations 64-byte aligned as the engine's arena places them.
    AlignedBuffer fin(in_n * 4), fout(out_n * 4);
    std::vector<float> fw(w_n), fb(s.cout), fslopes(s.cout, 0.1f);
    auto* fi = reinterpret_cast<float*>(fin.data());
    for (std::size_t i = 0; i < in_n; ++i) fi[i] = u(rng);
    for (float& v : fw) v = u(rng);
    for (float& v : fb) v = u(rng);
    Conv2dParams fp;
    fp.shape = s;
    fp.weights = fw.data();
    fp.bias = fb.data();
    fp.activation = layer.activation;
    fp.prelu_slopes = fslopes.data();
    Conv2dArgs fa;
    fa.in = fi;
    fa.in_pixel_stride = s.cin;
    fa.out = reinterpret_cast<float*>(fout.data());
    fa.out_pixel_stride = s.cout;
    const F32Conv2dUkernel* fk = f32_conv2d_choose(s, isa);
    AlignedBuffer fpacked(f32_conv2d_packed_bytes(s, *fk));
    PackedConv2d fpk;

    // int8: the same shape with realistic requantisation.
    AlignedBuffer qin(in_n), qout(out_n);
    std::vector<std::int8_t> qw(w_n);
    std::vector<std::int32_t> qb(s.cout, 1000), mult(s.cout), shift(s.cout), nmult(s.cout);
    auto* qi = reinterpret_cast<std::int8_t*>(qin.data());
    for (std::size_t i = 0; i < in_n; ++i) qi[i] = static_cast<std::int8_t>(byte(rng));
    for (auto& v : qw) v = static_cast<std::int8_t>(byte(rng) / 2);
    const S8Multiplier m = *s8_conv_multiplier(1.0 / (std::sqrt(macs / out_n) * 1000.0));
    const S8Multiplier nm = *s8_conv_multiplier(-0.1 / (std::sqrt(macs / out_n) * 1000.0));
    std::fill(mult.begin(), mult.end(), m.multiplier);
    std::fill(shift.begin(), shift.end(), m.rshift);
    std::fill(nmult.begin(), nmult.end(), nm.multiplier);
    std::vector<std::int32_t> nshift(s.cout, nm.rshift);
    S8Conv2dParams qp;
    qp.shape = s;
    qp.weights = qw.data();
    qp.bias = qb.data();
    qp.in_zero_point = -5;
    qp.activation = layer.activation;
    qp.requant = {mult.data(), shift.data(), nmult.data(), nshift.data(), 3, -128, 127};
    S8Conv2dArgs qa;
    qa.in = qi;
    qa.in_pixel_stride = s.cin;
    qa.out = reinterpret_cast<std::int8_t*>(qout.data());
    qa.out_pixel_stride = s.cout;
    const S8Conv2dUkernel* qk = s8_conv2d_choose(s, isa);
    for (const S8Conv2dUkernel& k : s8_conv2d_ukernels()) {
      if (opt.ukernel == k.name && s8_conv2d_ukernel_usable(k)) qk = &k;
    }
    AlignedBuffer qpacked(s8_conv2d_packed_bytes(s, *qk));
    PackedS8Conv2d qpk;

    Status st = f32_conv2d_pack(fp, *fk, fpacked.span(), &fpk);
    if (st.is_ok()) st = s8_conv2d_pack(qp, *qk, qpacked.span(), &qpk);
    if (!st.is_ok()) {
      std::printf("%s: %s\n", layer.name, st.to_string().c_str());
      return 1;
    }
    for (int threads = 1; threads <= opt.max_threads; ++threads) {
      ThreadPool pool(threads);
      const F32Conv2dTasks ft = f32_conv2d_tasks(fpk, threads);
      const S8Conv2dTasks qt = s8_conv2d_tasks(qpk, threads);
      const std::size_t fsb = f32_conv2d_scratch_bytes(fpk), qsb = s8_conv2d_scratch_bytes(qpk);
      AlignedBuffer fscratch(fsb * threads), qscratch(qsb * threads);
      const Timing f = time_it(
          [&] {
            pool.run(ft.count(), [&](int t, int w) {
              f32_conv2d_run(fpk, fa, ft, t, fscratch.data() + fsb * w);
            });
          },
          opt.min_time);
      const Timing q = time_it(
          [&] {
            pool.run(qt.count(), [&](int t, int w) {
              s8_conv2d_run(qpk, qa, qt, t, qscratch.data() + qsb * w);
            });
          },
          opt.min_time);
      auto row = [&](const char* prec, const char* kname, const Timing& t, double peak) {
        const double cpu_gmacs = macs / t.median_cpu / 1e9;
        std::printf("%-36s %-4s %-38s %3d %8.3f %8.1f %10.1f ", layer.name, prec, kname, threads,
                    t.best * 1e3, macs / t.best / 1e9, cpu_gmacs);
        if (peak > 0) {
          std::printf("%5.0f%%\n", 100.0 * cpu_gmacs / peak);
        } else {
          std::printf("%6s\n", "-");
        }
      };
      row("fp32", fk->name, f, fma_peak);
      row("int8", qk->name, q, qk->extension == IsaExtension::kAvx512Vnni ? dp_peak : 0.0);
      std::fflush(stdout);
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
    } else if (a.rfind("--ukernel=", 0) == 0) {
      opt.ukernel = a.substr(10);
    } else if (a.rfind("--threads=", 0) == 0) {
      opt.max_threads = std::max(1, std::atoi(a.substr(10).c_str()));
    } else if (a.rfind("--min-time=", 0) == 0) {
      opt.min_time = std::atof(a.substr(11).c_str());
    } else {
      std::fprintf(stderr,
                   "usage: %s [--isa=scalar|avx2|avx512|neon] [--ukernel=NAME] [--filter=TEXT] "
                   "[--threads=N] "
                   "[--min-time=SECONDS]\n",
                   argv[0]);
      return 2;
    }
  }
  return panonav::kernels::run(opt);
}
