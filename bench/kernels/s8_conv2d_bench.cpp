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
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "conv_bench_util.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/f32_conv2d.hpp"
#include "kernels/f32_conv2d_packed.hpp"
#include "kernels/s8_conv2d_packed.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {
namespace {

using bench::conv_shape;

struct Layer {
  const char* name;
  Conv2dShape shape;
  Activation activation = Activation::kNone;
};

// Sizes at the published 256 x 512 input (input sizes given; H x W x C), as f32_conv2d_bench.
std::vector<Layer> layers() {
  const Padding z = Padding::kZero, c = Padding::kCircular;
  return {
      {"3x3 64x128 128->128 zero (FB1)", conv_shape(64, 128, 128, 128, 3, 1, z),
       Activation::kPrelu},
      {"3x3 32x64 256->256 zero (FB2)", conv_shape(32, 64, 256, 256, 3, 1, z)},
      {"3x3 16x32 512->512 zero (FB3)", conv_shape(16, 32, 512, 512, 3, 1, z)},
      {"3x3 8x16 1024->1024 zero (FB4)", conv_shape(8, 16, 1024, 1024, 3, 1, z)},
      {"3x3 64x128 64->64 circ (WConv)", conv_shape(64, 128, 64, 64, 3, 1, c), Activation::kPrelu},
      {"1x1 64x128 64->256 (res1)", conv_shape(64, 128, 64, 256, 1, 1, z)},
      {"1x1 64x128 256->64 (res1)", conv_shape(64, 128, 256, 64, 1, 1, z), Activation::kRelu},
      {"1x1 8x16 2048->512 (res4)", conv_shape(8, 16, 2048, 512, 1, 1, z)},
      {"7x7/2 256x512 3->64 zero (stem)", conv_shape(256, 512, 3, 64, 7, 2, z), Activation::kRelu},
      {"3x3/2 64x128 128->128 zero (res2)", conv_shape(64, 128, 128, 128, 3, 2, z)},
      {"3x3 256x512 16->16 circ (WConv d6)", conv_shape(256, 512, 16, 16, 3, 1, c)},
      {"3x3 256x512 128->14 circ (semantic)", conv_shape(256, 512, 128, 14, 3, 1, c),
       Activation::kRelu},
  };
}

int run(const bench::BenchFlags& opt) {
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
  if (isa_extension_usable(IsaExtension::kAvx512Vnni)) {
    dp_peak = bench::best_of(bench::peak_vnni, 6, 0.03);
  }
  if (isa_usable(Isa::kAvx512)) fma_peak = bench::best_of(bench::peak_fma_avx512, 6, 0.03);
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
    if (!bench::selected(opt, layer.name)) continue;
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
      const bench::Timing f = bench::time_repeated(
          [&] {
            pool.run(ft.count(), [&](int t, int w) {
              f32_conv2d_run(fpk, fa, ft, t, fscratch.data() + fsb * w);
            });
          },
          opt.min_time);
      const bench::Timing q = bench::time_repeated(
          [&] {
            pool.run(qt.count(), [&](int t, int w) {
              s8_conv2d_run(qpk, qa, qt, t, qscratch.data() + qsb * w);
            });
          },
          opt.min_time);
      auto row = [&](const char* prec, const char* kname, const bench::Timing& t, double peak) {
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
  panonav::bench::BenchFlags opt;
  opt.min_time = 0.15;
  for (int i = 1; i < argc; ++i) {
    if (!panonav::bench::parse_bench_flag(argv[i], &opt)) {
      std::fprintf(stderr,
                   "usage: %s [--isa=scalar|avx2|avx512|neon] [--ukernel=NAME] [--filter=TEXT] "
                   "[--threads=N] [--min-time=SECONDS]\n",
                   argv[0]);
      return 2;
    }
  }
  return panonav::kernels::run(opt);
}
