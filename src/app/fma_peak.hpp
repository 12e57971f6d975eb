// SPDX-License-Identifier: Apache-2.0
// The machine's fp32 multiply-accumulate peak, measured with a register-only FMA loop (no
// memory traffic), so benchmarks can report "% of peak" from a figure taken in the same run.
#pragma once

namespace panonav::app {

// GMAC/s of one thread for the widest FMA this CPU runs (AVX-512, AVX2+FMA, NEON, or scalar
// FMA), timed for about `seconds`. Writes the instruction set used to *isa.
double measure_fp32_peak_gmacs(double seconds, const char** isa);

}  // namespace panonav::app
