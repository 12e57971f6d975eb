// SPDX-License-Identifier: Apache-2.0
// The one list of fp32 conv2d micro-kernels: PANONAV_F32_CONV2D_UKERNEL(isa, mr, nr, vw, fn).
// Declarations, the registry (and through it f32_conv2d_choose, tests and benchmarks) expand
// from it. Order within an ISA breaks cost ties: earlier wins.
// No include guard: included once per expansion.

PANONAV_F32_CONV2D_UKERNEL(Isa::kScalar, 4, 4, 1, f32_conv2d_ukernel_4x4__scalar)

#if defined(__x86_64__)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, 6, 16, 8, f32_conv2d_ukernel_6x16__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, 4, 24, 8, f32_conv2d_ukernel_4x24__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx2, 12, 8, 8, f32_conv2d_ukernel_12x8__avx2)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, 6, 64, 16, f32_conv2d_ukernel_6x64__avx512f)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, 8, 48, 16, f32_conv2d_ukernel_8x48__avx512f)
PANONAV_F32_CONV2D_UKERNEL(Isa::kAvx512, 12, 32, 16, f32_conv2d_ukernel_12x32__avx512f)
#endif

#if defined(__aarch64__)
PANONAV_F32_CONV2D_UKERNEL(Isa::kNeon, 6, 16, 4, f32_conv2d_ukernel_6x16__neon)
PANONAV_F32_CONV2D_UKERNEL(Isa::kNeon, 12, 8, 4, f32_conv2d_ukernel_12x8__neon)
#endif
