// SPDX-License-Identifier: Apache-2.0
// YUV -> 8-bit RGB for the camera formats (YUYV 4:2:2, NV12 4:2:0), one row at a time, in exact
// integer arithmetic so that every ISA and the Python fixture tool give the same bytes.
//
// BT.601 (Kr = 0.299, Kb = 0.114), the matrix UVC webcams and most V4L2 drivers use. With
// Y' = Y - y_offset, U' = U - 128, V' = V - 128 and coefficients in Q14 (value * 2^14, rounded):
//   R = clamp((y_scale * Y' + r_v * V'              + 8192) >> 14, 0, 255)
//   G = clamp((y_scale * Y' - g_u * U' - g_v * V'  + 8192) >> 14, 0, 255)
//   B = clamp((y_scale * Y' + b_u * U'              + 8192) >> 14, 0, 255)
// (>> is the arithmetic shift, i.e. floor division; +8192 makes it round half up.)
//   limited range ("studio swing", Y 16..235, UV 16..240, the UVC default):
//     y_offset 16, y_scale 19077 (255/219), r_v 26149 (1.402 * 255/224), g_u 6419
//     (0.344136 * 255/224), g_v 13320 (0.714136 * 255/224), b_u 33050 (1.772 * 255/224)
//   full range (JFIF, Y and UV 0..255):
//     y_offset 0, y_scale 16384 (1), r_v 22970 (1.402), g_u 5638 (0.344136), g_v 11700
//     (0.714136), b_u 29032 (1.772)
// Chroma is replicated, not interpolated: both pixels of a YUYV pair, and the 2 x 2 pixels of an
// NV12 block, use the same U and V (the siting-agnostic choice; any chroma filter would blur
// colour edges without adding detail the network can use).
#pragma once

#include <cstdint>

#include "kernels/dispatch.hpp"
#include "panonav/preprocess.hpp"

namespace panonav::vision {

using panonav::YuvRange;  // panonav/preprocess.hpp

const char* yuv_range_name(YuvRange range);

struct YuvCoefficients {
  std::int32_t y_offset;
  std::int32_t y_scale, r_v, g_u, g_v, b_u;  // Q14
};

inline constexpr int kYuvFractionBits = 14;

YuvCoefficients yuv_coefficients(YuvRange range);

// One row of `width` pixels (even) from YUYV bytes (Y0 U Y1 V per pixel pair) to RGB.
void yuyv_row_to_rgb(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                     std::uint8_t* rgb);

// One row of `width` pixels (even) from an NV12 luma row and the interleaved U V row that covers
// it (row y / 2 of the chroma plane) to RGB.
void nv12_row_to_rgb(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                     const YuvCoefficients& c, std::uint8_t* rgb);

// The same conversions writing three planes (R, G, B: `width` bytes each), the layout the
// streaming resize takes from converted rows: every channel is then a contiguous run, which SIMD
// stores directly without re-interleaving. __scalar is the reference; yuv_planar_kernels()
// returns the variant of the process's kernels::Isa, which gives the same bytes.
void yuyv_row_to_planes__scalar(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                                std::uint8_t* r, std::uint8_t* g, std::uint8_t* b);
void nv12_row_to_planes__scalar(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                                const YuvCoefficients& c, std::uint8_t* r, std::uint8_t* g,
                                std::uint8_t* b);
#if defined(__x86_64__) || defined(_M_X64)
// AVX2, sixteen pixels per step; only for a kernels::Isa that includes AVX2.
void yuyv_row_to_planes__avx2(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                              std::uint8_t* r, std::uint8_t* g, std::uint8_t* b);
void nv12_row_to_planes__avx2(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                              const YuvCoefficients& c, std::uint8_t* r, std::uint8_t* g,
                              std::uint8_t* b);
#endif
#if defined(__aarch64__)
// NEON is part of aarch64, so these need no run-time check.
void yuyv_row_to_planes__neon(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                              std::uint8_t* r, std::uint8_t* g, std::uint8_t* b);
void nv12_row_to_planes__neon(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                              const YuvCoefficients& c, std::uint8_t* r, std::uint8_t* g,
                              std::uint8_t* b);
#endif

struct YuvPlanarKernels {
  const char* isa;
  void (*yuyv)(const std::uint8_t*, int, const YuvCoefficients&, std::uint8_t*, std::uint8_t*,
               std::uint8_t*);
  void (*nv12)(const std::uint8_t*, const std::uint8_t*, int, const YuvCoefficients&, std::uint8_t*,
               std::uint8_t*, std::uint8_t*);
};

// The SIMD kernels need every coefficient to fit int16 (b_u as b_u / 2 on doubled U'); both
// ranges' do, and other sets get the scalar kernels. AVX2 serves kAvx2 and kAvx512, NEON kNeon,
// and kScalar is the reference. Without `isa`: kernels::selected_isa_or_scalar() (PANONAV_ISA).
YuvPlanarKernels yuv_planar_kernels(const YuvCoefficients& c, kernels::Isa isa);
YuvPlanarKernels yuv_planar_kernels(const YuvCoefficients& c);

}  // namespace panonav::vision
