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
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "conv_bench_util.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/f32_conv2d.hpp"
#include "kernels/f32_conv2d_packed.hpp"

namespace panonav::kernels {
namespace {

constexpr double kStatedPeakPerCore = 32.0;  // GMAC/s, TARGETS.md

using bench::conv_macs;
using bench::conv_shape;

struct Layer {
  const char* name;
  Conv2dShape shape;
  Activation activation = Activation::kNone;
  ResidualMode residual_mode = ResidualMode::kNone;
};

// Sizes at the published 256 x 512 input (input sizes given; H x W x C).
std::vector<Layer> layers() {
  const Padding z = Padding::kZero, c = Padding::kCircular;
  return {
      {"3x3 64x128 128->128 zero (FB1)", conv_shape(64, 128, 128, 128, 3, 1, z), Activation::kPrelu,
       ResidualMode::kAfterActivation},
      {"3x3 32x64 256->256 zero (FB2)", conv_shape(32, 64, 256, 256, 3, 1, z)},
      {"3x3 16x32 512->512 zero (FB3)", conv_shape(16, 32, 512, 512, 3, 1, z)},
      {"3x3 8x16 1024->1024 zero (FB4)", conv_shape(8, 16, 1024, 1024, 3, 1, z)},
      {"3x3 64x128 64->64 circ (WConv)", conv_shape(64, 128, 64, 64, 3, 1, c), Activation::kPrelu},
      {"1x1 64x128 64->256 (res1)", conv_shape(64, 128, 64, 256, 1, 1, z)},
      {"1x1 64x128 256->64 (res1)", conv_shape(64, 128, 256, 64, 1, 1, z), Activation::kRelu},
      {"1x1 8x16 2048->512 (res4)", conv_shape(8, 16, 2048, 512, 1, 1, z)},
      {"1x1 8x16 2048->1024 (convB4)", conv_shape(8, 16, 2048, 1024, 1, 1, z)},
      {"1x1 8x16 512->2048 (res4)", conv_shape(8, 16, 512, 2048, 1, 1, z), Activation::kNone,
       ResidualMode::kBeforeActivation},
      {"7x7/2 256x512 3->64 zero (stem)", conv_shape(256, 512, 3, 64, 7, 2, z), Activation::kRelu},
      {"3x3/2 64x128 128->128 zero (res2)", conv_shape(64, 128, 128, 128, 3, 2, z)},
      {"1x1/2 64x128 256->512 (res2 down)", conv_shape(64, 128, 256, 512, 1, 2, z)},
      {"3x3 256x512 16->16 circ (WConv d6)", conv_shape(256, 512, 16, 16, 3, 1, c)},
      {"3x3 256x512 8->8 zero (FB d6)", conv_shape(256, 512, 8, 8, 3, 1, z)},
      {"3x3 256x512 4->4 circ (head)", conv_shape(256, 512, 4, 4, 3, 1, c)},
      {"3x3 256x512 128->14 circ (semantic)", conv_shape(256, 512, 128, 14, 3, 1, c),
       Activation::kRelu},
      {"3x3 256x512 128->1 circ (depth)", conv_shape(256, 512, 128, 1, 3, 1, c), Activation::kRelu},
  };
}

// The best of several short runs of the widest FMA loop this CPU has.
double measured_peak() {
#if defined(__x86_64__)
  if (isa_usable(Isa::kAvx512)) return bench::best_of(bench::peak_fma_avx512, 8, 0.05);
  if (isa_usable(Isa::kAvx2)) return bench::best_of(bench::peak_fma_avx2, 8, 0.05);
#endif
  return 0.0;
}

struct Options {
  bench::BenchFlags flags;
  std::vector<Layer> custom;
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
    if (!bench::selected(opt.flags, layer.name)) continue;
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
    const double macs = conv_macs(s);

    for (Isa isa : usable_isas()) {
      if (!opt.flags.isa.empty() && opt.flags.isa != isa_name(isa)) continue;
      const F32Conv2dUkernel* k = f32_conv2d_choose(s, isa);
      if (!opt.flags.ukernel.empty()) {
        k = nullptr;
        for (const F32Conv2dUkernel& u : f32_conv2d_ukernels()) {
          if (u.isa == isa && opt.flags.ukernel == u.name) k = &u;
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
      for (int threads = 1; threads <= opt.flags.max_threads; ++threads) {
        ThreadPool pool(threads);
        const F32Conv2dTasks tasks = f32_conv2d_tasks(packed, threads);
        const std::size_t sb = f32_conv2d_scratch_bytes(packed);
        AlignedBuffer scratch(sb * threads);
        auto once = [&] {
          pool.run(tasks.count(), [&](int t, int w) {
            f32_conv2d_run(packed, args, tasks, t, scratch.data() + sb * w);
          });
        };
        const bench::Timing t = bench::time_repeated(once, opt.flags.min_time);
        const double best = t.best;
        const double gmacs = macs / best / 1e9;
        const double cpu_gmacs = macs / t.median_cpu / 1e9;
        std::printf("%-36s %-7s %-34s %3d %9.3f %9.3f %8.1f %6.0f%% %10.1f ", layer.name,
                    isa_name(isa), k->name, threads, t.median * 1e3, best * 1e3, gmacs,
                    100.0 * gmacs / (kStatedPeakPerCore * threads), cpu_gmacs);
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
    if (panonav::bench::parse_bench_flag(a, &opt.flags)) {
      continue;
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
          {name.c_str(), panonav::bench::conv_shape(v[0], v[1], v[2], v[3], v[4], v[5],
                                                    std::strcmp(pad, "circ") == 0
                                                        ? panonav::kernels::Padding::kCircular
                                                        : panonav::kernels::Padding::kZero)});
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
