# SPDX-License-Identifier: Apache-2.0
panonav_add_component(fft complex_fft.cpp rfft2.cpp)
# Where a channel lands (a vector lane or the scalar tail loop) depends on how callers split
# channels across threads. Fusing a*b+c into one FMA in some of those places but not others
# (GCC does so by default on aarch64) would make the output bits depend on the thread count.
target_compile_options(panonav_fft PRIVATE -ffp-contract=off)
