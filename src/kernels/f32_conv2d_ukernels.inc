// SPDX-License-Identifier: Apache-2.0
// The one list of fp32 conv2d micro-kernels: PANONAV_F32_CONV2D_UKERNEL(isa, kind, mr, nr, vw, fn).
// Declarations, the registry (and through it f32_conv2d_choose, tests and benchmarks) expand
// from it. Order within an ISA breaks cost ties: earlier wins.
// No include guard: included once per expansion.

PANONAV_F32_CONV2D_UKERNEL(Isa::kScalar, kChannels, 4, 4, 1, f32_conv2d_ukernel_4x4__scalar)

#if defined(__x86_64__)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, kChannels, 6, 16, 8, f32_conv2d_ukernel_6x16__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, kChannels, 4, 24, 8, f32_conv2d_ukernel_4x24__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, kChannels, 12, 8, 8, f32_conv2d_ukernel_12x8__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, kDot, 8, 1, 8, f32_conv2d_ukernel_dot_8x1__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, kDot, 4, 2, 8, f32_conv2d_ukernel_dot_4x2__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, kDot, 3, 4, 8, f32_conv2d_ukernel_dot_3x4__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, kChannels, 6, 64, 16, f32_conv2d_ukernel_6x64__avx512f)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, kChannels, 8, 48, 16, f32_conv2d_ukernel_8x48__avx512f)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, kChannels, 12, 32, 16, f32_conv2d_ukernel_12x32__avx512f)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, kDot, 12, 1, 16, f32_conv2d_ukernel_dot_12x1__avx512f)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, kDot, 8, 2, 16, f32_conv2d_ukernel_dot_8x2__avx512f)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, kDot, 6, 4, 16, f32_conv2d_ukernel_dot_6x4__avx512f)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, kDot, 3, 8, 16, f32_conv2d_ukernel_dot_3x8__avx512f)
#endif

#if defined(__aarch64__)
PANONAV_F32_CONV2D_UKERNEL(Isa::kNeon, kChannels, 4, 16, 4, f32_conv2d_ukernel_4x16__neon)
PANONAV_F32_CONV2D_UKERNEL(Isa::kNeon, kChannels, 8, 8, 4, f32_conv2d_ukernel_8x8__neon)
PANONAV_F32_CONV2D_UKERNEL(Isa::kNeon, kDot, 12, 1, 4, f32_conv2d_ukernel_dot_12x1__neon)
PANONAV_F32_CONV2D_UKERNEL(Isa::kNeon, kDot, 8, 2, 4, f32_conv2d_ukernel_dot_8x2__neon)
PANONAV_F32_CONV2D_UKERNEL(Isa::kNeon, kDot, 6, 4, 4, f32_conv2d_ukernel_dot_6x4__neon)
PANONAV_F32_CONV2D_UKERNEL(Isa::kNeon, kDot, 3, 8, 4, f32_conv2d_ukernel_dot_3x8__neon)
#endif
