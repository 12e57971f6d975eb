// SPDX-License-Identifier: Apache-2.0
#include "app/int8_peak.hpp"

#include <chrono>

#if defined(__x86_64__)
#include <immintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace panonav::app {
namespace {

using kernels::Isa;
using kernels::IsaExtension;

// The chains are separate variables, not an array: with an array GCC 12 interchanges the loops
// and keeps the accumulators in memory, which measures store forwarding instead.
#define PANONAV_X12(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11)
#define PANONAV_X24(X) \
  PANONAV_X12(X) X(12) X(13) X(14) X(15) X(16) X(17) X(18) X(19) X(20) X(21) X(22) X(23)

#if defined(__x86_64__)
// 24 chains: Zen 5 issues two vpdpbusd zmm a cycle at a latency of 4-5, so at least 10 are
// needed; 24 also covers cores with a longer latency and leaves zmm for the operands.
constexpr int kVnniAcc = 24;
__attribute__((target("avx512f,avx512bw,avx512vnni"))) std::uint32_t run_vnni(long reps,
                                                                              std::int8_t x,
                                                                              std::int8_t w) {
#define PANONAV_DECL(n) __m512i a##n = _mm512_setzero_si512();
  PANONAV_X24(PANONAV_DECL)
#undef PANONAV_DECL
  __m512i vx = _mm512_set1_epi8(x), vw = _mm512_set1_epi8(w);
  // The instruction itself, not the intrinsic: GCC 12 copies the destructive accumulator
  // around every intrinsic call.
#define PANONAV_STEP(n) __asm__("vpdpbusd %2, %1, %0" : "+v"(a##n) : "v"(vx), "v"(vw));
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInt8PeakInner; ++i) {
      PANONAV_X24(PANONAV_STEP)
    }
  }
#undef PANONAV_STEP
#define PANONAV_KEEP(n) __asm__ volatile("" : : "v"(a##n));
  PANONAV_X24(PANONAV_KEEP)
#undef PANONAV_KEEP
  // A plain store, not a cast to xmm: GCC 12 warns falsely inside that intrinsic.
  std::uint32_t out[16];
  _mm512_storeu_si512(out, a0);
  return out[0];
}

// AVX2 kernels widen to int16 and use vpmaddwd (pair sums into int32) + vpaddd: 16 MACs a
// pair of instructions. 12 chains and the operands fit the 16 ymm registers.
constexpr int kAvx2Acc = 12;
__attribute__((target("avx2"))) std::uint32_t run_avx2(long reps, std::int8_t x, std::int8_t w) {
#define PANONAV_DECL(n) __m256i a##n = _mm256_setzero_si256();
  PANONAV_X12(PANONAV_DECL)
#undef PANONAV_DECL
  __m256i vx = _mm256_set1_epi16(x), vw = _mm256_set1_epi16(w);
  __asm__("" : "+x"(vx), "+x"(vw));  // opaque: no folding of the constant products
  // vx re-made opaque before every product: otherwise the 12 equal products are one.
#define PANONAV_STEP(n)   \
  __asm__("" : "+x"(vx)); \
  a##n = _mm256_add_epi32(a##n, _mm256_madd_epi16(vx, vw));
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInt8PeakInner; ++i) {
      PANONAV_X12(PANONAV_STEP)
    }
  }
#undef PANONAV_STEP
#define PANONAV_KEEP(n) __asm__ volatile("" : : "x"(a##n));
  PANONAV_X12(PANONAV_KEEP)
#undef PANONAV_KEEP
  std::uint32_t out[8];
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), a0);
  return out[0];
}
#elif defined(__aarch64__)
constexpr int kNeonAcc = 24;
__attribute__((target("arch=armv8.2-a+dotprod"))) std::uint32_t run_sdot(long reps, std::int8_t x,
                                                                         std::int8_t w) {
#define PANONAV_DECL(n) int32x4_t a##n = vdupq_n_s32(0);
  PANONAV_X24(PANONAV_DECL)
#undef PANONAV_DECL
  int8x16_t vx = vdupq_n_s8(x), vw = vdupq_n_s8(w);
  __asm__("" : "+w"(vx), "+w"(vw));
#define PANONAV_STEP(n) a##n = vdotq_s32(a##n, vx, vw);
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInt8PeakInner; ++i) {
      PANONAV_X24(PANONAV_STEP)
      __asm__("" : "+w"(vx));
    }
  }
#undef PANONAV_STEP
#define PANONAV_KEEP(n) __asm__ volatile("" : : "w"(a##n));
  PANONAV_X24(PANONAV_KEEP)
#undef PANONAV_KEEP
  return static_cast<std::uint32_t>(vgetq_lane_s32(a0, 0));
}

// Without the dot product the kernels multiply int16-widened values with smlal.
std::uint32_t run_smlal(long reps, std::int8_t x, std::int8_t w) {
#define PANONAV_DECL(n) int32x4_t a##n = vdupq_n_s32(0);
  PANONAV_X24(PANONAV_DECL)
#undef PANONAV_DECL
  int16x4_t vx = vdup_n_s16(x), vw = vdup_n_s16(w);
  __asm__("" : "+w"(vx), "+w"(vw));
#define PANONAV_STEP(n) a##n = vmlal_s16(a##n, vx, vw);
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInt8PeakInner; ++i) {
      PANONAV_X24(PANONAV_STEP)
      __asm__("" : "+w"(vx));
    }
  }
#undef PANONAV_STEP
#define PANONAV_KEEP(n) __asm__ volatile("" : : "w"(a##n));
  PANONAV_X24(PANONAV_KEEP)
#undef PANONAV_KEEP
  return static_cast<std::uint32_t>(vgetq_lane_s32(a0, 0));
}
#endif

constexpr int kScalarAcc = 8;
std::uint32_t run_scalar(long reps, std::int8_t x, std::int8_t w) {
  std::uint32_t acc[kScalarAcc] = {};
  std::int32_t vx = x, vw = w;
  for (long r = 0; r < reps; ++r) {
    for (long i = 0; i < kInt8PeakInner; ++i) {
      // Opaque before every product: otherwise the compiler shares one product among the
      // chains or sums the constant products in closed form.
#pragma GCC unroll 8
      for (auto& a : acc) {
        __asm__("" : "+r"(vx));
        a += static_cast<std::uint32_t>(vx * vw);
      }
    }
  }
  for (int i = 1; i < kScalarAcc; ++i) __asm__ volatile("" : : "r"(acc[i]));
  return acc[0];
}

#undef PANONAV_X24
#undef PANONAV_X12

constexpr Int8PeakLoop kScalar{"scalar multiply-add", kScalarAcc, 1, 1, run_scalar};
#if defined(__x86_64__)
constexpr Int8PeakLoop kVnni{"vpdpbusd zmm", kVnniAcc, 16, 4, run_vnni};
constexpr Int8PeakLoop kAvx2{"vpmaddwd+vpaddd ymm", kAvx2Acc, 8, 2, run_avx2};
#elif defined(__aarch64__)
constexpr Int8PeakLoop kSdot{"sdot", kNeonAcc, 4, 4, run_sdot};
constexpr Int8PeakLoop kSmlal{"smlal", kNeonAcc, 4, 1, run_smlal};
#endif

}  // namespace

const Int8PeakLoop& int8_peak_loop(Isa isa) {
#if defined(__x86_64__)
  if (isa == Isa::kAvx512 && kernels::isa_extension_usable(IsaExtension::kAvx512Vnni)) {
    return kVnni;
  }
  if ((isa == Isa::kAvx512 || isa == Isa::kAvx2) && kernels::isa_usable(Isa::kAvx2)) return kAvx2;
#elif defined(__aarch64__)
  if (isa == Isa::kNeon) {
    return kernels::isa_extension_usable(IsaExtension::kNeonDot) ? kSdot : kSmlal;
  }
#endif
  (void)isa;
  return kScalar;
}

double measure_int8_peak_gmacs(Isa isa, double seconds, const char** instruction) {
  const Int8PeakLoop& loop = int8_peak_loop(isa);
  *instruction = loop.instruction;
  volatile std::uint32_t sink = loop.run(4, 1, 1);  // warm up clocks
  long reps = 8;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    sink = sink + loop.run(reps, 1, 1);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s >= seconds || reps > (1L << 30)) {
      const double macs =
          static_cast<double>(reps) * kInt8PeakInner * loop.accumulators * loop.lanes * loop.group;
      return macs / s * 1e-9;
    }
    reps *= 2;
  }
}

}  // namespace panonav::app
