// SPDX-License-Identifier: Apache-2.0
#include "conv_bench_util.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <vector>

namespace panonav::bench {

double cpu_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

#if defined(__x86_64__)
namespace {

// Repeats a million passes of a register-only instruction block until `seconds` of this
// thread's CPU time have gone; returns passes per CPU second.
template <typename Block>
double passes_per_cpu_second(double seconds, Block block) {
  long passes = 0;
  const double t0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  double elapsed = 0;
  do {
    for (int r = 0; r < 1000000; ++r) block();
    passes += 1000000;
    elapsed = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - t0;
  } while (elapsed < seconds);
  return static_cast<double>(passes) / elapsed;
}

#define PANONAV_ZMM_CLOBBERS                                                                    \
  "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10",      \
      "xmm11", "xmm12", "xmm13", "xmm14", "xmm15", "xmm16", "xmm17", "xmm18", "xmm19", "xmm20", \
      "xmm21", "xmm22", "xmm23"
#define PANONAV_24(OP)                                                                            \
  OP(0)                                                                                           \
  OP(1) OP(2) OP(3) OP(4) OP(5) OP(6) OP(7) OP(8) OP(9) OP(10) OP(11) OP(12) OP(13) OP(14) OP(15) \
      OP(16) OP(17) OP(18) OP(19) OP(20) OP(21) OP(22) OP(23)
#define PANONAV_12(OP) OP(0) OP(1) OP(2) OP(3) OP(4) OP(5) OP(6) OP(7) OP(8) OP(9) OP(10) OP(11)

__attribute__((target("avx512f"))) void fma_zmm_block() {
#define PANONAV_OP(n) "vfmadd231ps %%zmm30, %%zmm31, %%zmm" #n "\n\t"
  __asm__ volatile(PANONAV_24(PANONAV_OP)::: PANONAV_ZMM_CLOBBERS);
#undef PANONAV_OP
}

__attribute__((target("avx2,fma"))) void fma_ymm_block() {
#define PANONAV_OP(n) "vfmadd231ps %%ymm14, %%ymm15, %%ymm" #n "\n\t"
  __asm__ volatile(PANONAV_12(PANONAV_OP)::
                       : "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8",
                         "xmm9", "xmm10", "xmm11");
#undef PANONAV_OP
}

__attribute__((target("avx512f,avx512vnni"))) void vnni_zmm_block() {
#define PANONAV_OP(n) "vpdpbusd %%zmm30, %%zmm31, %%zmm" #n "\n\t"
  __asm__ volatile(PANONAV_24(PANONAV_OP)::: PANONAV_ZMM_CLOBBERS);
#undef PANONAV_OP
}

#undef PANONAV_12
#undef PANONAV_24
#undef PANONAV_ZMM_CLOBBERS

}  // namespace

double peak_fma_avx512(double seconds) {
  return passes_per_cpu_second(seconds, fma_zmm_block) * 24.0 * 16.0 / 1e9;
}
double peak_fma_avx2(double seconds) {
  return passes_per_cpu_second(seconds, fma_ymm_block) * 12.0 * 8.0 / 1e9;
}
double peak_vnni(double seconds) {
  return passes_per_cpu_second(seconds, vnni_zmm_block) * 24.0 * 64.0 / 1e9;
}
#endif

double best_of(double (*peak)(double), int runs, double seconds) {
  double best = 0;
  for (int r = 0; r < runs; ++r) best = std::max(best, peak(seconds));
  return best;
}

kernels::Conv2dShape conv_shape(int h, int w, int cin, int cout, int k, int stride,
                                kernels::Padding padding) {
  kernels::Conv2dShape s;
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

double conv_macs(const kernels::Conv2dShape& s) {
  return static_cast<double>(s.out_h) * s.out_w * s.cout * s.kh * s.kw * s.cin;
}

Timing time_repeated(const std::function<void()>& once, double min_time) {
  using Clock = std::chrono::steady_clock;
  once();
  std::vector<double> wall, cpu;
  const auto start = Clock::now();
  while (wall.size() < 3 ||
         (std::chrono::duration<double>(Clock::now() - start).count() < min_time &&
          wall.size() < 1000)) {
    const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
    const auto t0 = Clock::now();
    once();
    wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    cpu.push_back(cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall.front(), wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

bool parse_bench_flag(const std::string& a, BenchFlags* flags) {
  auto value = [&a](const char* prefix, std::string* out) {
    const std::string p = prefix;
    if (a.rfind(p, 0) != 0) return false;
    *out = a.substr(p.size());
    return true;
  };
  std::string v;
  if (value("--isa=", &flags->isa) || value("--ukernel=", &flags->ukernel) ||
      value("--filter=", &flags->filter)) {
    return true;
  }
  if (value("--threads=", &v)) {
    flags->max_threads = std::max(1, std::atoi(v.c_str()));
    return true;
  }
  if (value("--min-time=", &v)) {
    flags->min_time = std::atof(v.c_str());
    return true;
  }
  return false;
}

bool selected(const BenchFlags& flags, const char* name) {
  return flags.filter.empty() || std::string(name).find(flags.filter) != std::string::npos;
}

}  // namespace panonav::bench
