// SPDX-License-Identifier: Apache-2.0
#include "app/fma_peak.hpp"

#include <chrono>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace panonav::app {
namespace {

// Independent accumulator chains hide the FMA latency: 12 chains of a 4-cycle FMA on 2 ports
// need 8; 12 covers every core we target.
constexpr long kInner = 1 << 16;

#if defined(__x86_64__)
__attribute__((target("avx512f"))) double run_avx512(long reps) {
  __m512 acc[12];
  for (auto& a : acc) a = _mm512_set1_ps(0.0f);
  const __m512 x = _mm512_set1_ps(0.999999f), y = _mm512_set1_ps(1e-7f);
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInner; ++i) {
      for (auto& a : acc) a = _mm512_fmadd_ps(a, x, y);
    }
  }
  __m512 s = acc[0];
  for (int i = 1; i < 12; ++i) s = _mm512_add_ps(s, acc[i]);
  // A plain store, not _mm512_reduce_add_ps: GCC 12 warns falsely inside that intrinsic.
  float out[16];
  _mm512_storeu_ps(out, s);
  return static_cast<double>(out[0]);
}

__attribute__((target("avx2,fma"))) double run_avx2(long reps) {
  __m256 acc[12];
  for (auto& a : acc) a = _mm256_set1_ps(0.0f);
  const __m256 x = _mm256_set1_ps(0.999999f), y = _mm256_set1_ps(1e-7f);
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInner; ++i) {
      for (auto& a : acc) a = _mm256_fmadd_ps(a, x, y);
    }
  }
  float out[8];
  __m256 s = acc[0];
  for (int i = 1; i < 12; ++i) s = _mm256_add_ps(s, acc[i]);
  _mm256_storeu_ps(out, s);
  return static_cast<double>(out[0]);
}
#elif defined(__aarch64__)
double run_neon(long reps) {
  float32x4_t acc[12];
  for (auto& a : acc) a = vdupq_n_f32(0.0f);
  const float32x4_t x = vdupq_n_f32(0.999999f), y = vdupq_n_f32(1e-7f);
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInner; ++i) {
      for (auto& a : acc) a = vfmaq_f32(y, a, x);
    }
  }
  float32x4_t s = acc[0];
  for (int i = 1; i < 12; ++i) s = vaddq_f32(s, acc[i]);
  return static_cast<double>(vgetq_lane_f32(s, 0));
}
#endif

double run_scalar(long reps) {
  float acc[12] = {};
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInner; ++i) {
      for (float& a : acc) a = std::fma(a, 0.999999f, 1e-7f);
    }
  }
  double s = 0;
  for (float a : acc) s += a;
  return s;
}

}  // namespace

double measure_fp32_peak_gmacs(double seconds, const char** isa) {
  double (*fn)(long) = run_scalar;
  int lanes = 1;
  *isa = "scalar";
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx512f")) {
    fn = run_avx512;
    lanes = 16;
    *isa = "avx512";
  } else if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    fn = run_avx2;
    lanes = 8;
    *isa = "avx2";
  }
#elif defined(__aarch64__)
  fn = run_neon;
  lanes = 4;
  *isa = "neon";
#endif
  volatile double sink = fn(4);  // warm up clocks and caches
  long reps = 8;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    sink = sink + fn(reps);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s >= seconds || reps > (1L << 30)) {
      const double macs = static_cast<double>(reps) * kInner * 12.0 * lanes;
      return macs / s * 1e-9;
    }
    reps *= 2;
  }
}

}  // namespace panonav::app
