// SPDX-License-Identifier: Apache-2.0
// The one list of int8 conv2d micro-kernels:
//   PANONAV_S8_CONV2D_UKERNEL(isa, extension, mr, nr, lanes, group, input_offset, fn)
// Declarations, the registry, s8_conv2d_choose, the tests and the benchmark expand from it.
// Names: s8_conv2d_ukernel_<mr>x<nr>c<group>__<isa>. No include guard: included per expansion.

PANONAV_S8_CONV2D_UKERNEL(Isa::kScalar, IsaExtension::kNone, 4, 4, 1, 4, 0,
                          s8_conv2d_ukernel_4x4c4__scalar)

#if defined(__x86_64__)
PANONAV_S8_CONV2D_UKERNEL(Isa::kAvx2, IsaExtension::kNone, 4, 16, 8, 2, 0,
                          s8_conv2d_ukernel_4x16c2__avx2)
PANONAV_S8_CONV2D_UKERNEL(Isa::kAvx2, IsaExtension::kNone, 8, 8, 8, 2, 0,
                          s8_conv2d_ukernel_8x8c2__avx2)
// Earlier wins ties of s8_conv2d_choose's cost (padded work): 14x16 measured fastest.
PANONAV_S8_CONV2D_UKERNEL(Isa::kAvx512, IsaExtension::kAvx512Vnni, 14, 16, 16, 4, 128,
                          s8_conv2d_ukernel_14x16c4__avx512vnni)
PANONAV_S8_CONV2D_UKERNEL(Isa::kAvx512, IsaExtension::kAvx512Vnni, 8, 32, 16, 4, 128,
                          s8_conv2d_ukernel_8x32c4__avx512vnni)
#endif

#if defined(__aarch64__)
PANONAV_S8_CONV2D_UKERNEL(Isa::kNeon, IsaExtension::kNone, 4, 16, 8, 1, 0,
                          s8_conv2d_ukernel_4x16c1__neon)
PANONAV_S8_CONV2D_UKERNEL(Isa::kNeon, IsaExtension::kNeonDot, 4, 16, 4, 4, 0,
                          s8_conv2d_ukernel_4x16c4__neondot)
PANONAV_S8_CONV2D_UKERNEL(Isa::kNeon, IsaExtension::kNeonDot, 8, 8, 4, 4, 0,
                          s8_conv2d_ukernel_8x8c4__neondot)
#endif
