// SPDX-License-Identifier: Apache-2.0
// The machine's int8 multiply-accumulate peak, measured with a register-only loop of the
// instruction the int8 convolution kernels of an ISA are built on (vpdpbusd, vpmaddwd, sdot,
// smlal), so `bench --peak` can report an int8 engine's "% of peak" from the same run.
#pragma once

#include <cstdint>

#include "kernels/dispatch.hpp"

namespace panonav::app {

// Steps of the inner loop per repetition, each step one instruction per accumulator.
inline constexpr long kInt8PeakInner = 1 << 14;

struct Int8PeakLoop {
  const char* instruction;  // e.g. "vpdpbusd zmm"
  int accumulators;         // independent chains (enough to hide the instruction's latency)
  int lanes;                // int32 accumulator lanes per instruction
  int group;                // products summed into each lane per instruction
  // Runs reps * kInt8PeakInner steps with every input byte x (0 <= x < 128: unsigned for
  // vpdpbusd) and every weight byte w; returns lane 0 of the first accumulator (wraps
  // modulo 2^32 as the instruction does), so a test can check that each step really adds
  // `group` products per lane.
  std::uint32_t (*run)(long reps, std::int8_t x, std::int8_t w);
};

// The loop for the int8 kernels that s8_conv2d_choose takes under `isa` on this CPU: VNNI's
// vpdpbusd where AVX-512 VNNI is usable, AVX2's sign-extended vpmaddwd + vpaddd otherwise on
// x86-64, sdot with FEAT_DotProd and smlal without on AArch64, else a scalar multiply-add.
const Int8PeakLoop& int8_peak_loop(kernels::Isa isa);

// GMAC/s of one thread running that loop for about `seconds`.
double measure_int8_peak_gmacs(kernels::Isa isa, double seconds, const char** instruction);

}  // namespace panonav::app
