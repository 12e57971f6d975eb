// SPDX-License-Identifier: Apache-2.0
// The instruction sets panonav has kernels for. An unset choice (std::nullopt in the options
// that take one) means the PANONAV_ISA environment variable if set, else the best this CPU runs;
// every choice gives the same output bits (docs/API.md).
#pragma once

#include <cstdint>
#include <string_view>

#include "panonav/status.hpp"

namespace panonav {

enum class Isa : std::uint8_t {
  kScalar,  // portable C++, every target
  kAvx2,    // x86-64 AVX2 + FMA3
  kAvx512,  // x86-64 AVX-512 F, BW, VL, DQ (+ AVX2, FMA3); a Xeon Phi (F only) gets kAvx2
  kNeon,    // aarch64 Advanced SIMD (baseline there)
};

// "scalar", "avx2", "avx512", "neon": the spellings PANONAV_ISA and --isa accept.
const char* isa_name(Isa isa);
// InvalidArgument naming the accepted spellings for anything else.
Result<Isa> parse_isa(std::string_view name);
// True if this binary contains kernels for `isa` and the CPU (and OS) can execute them.
bool isa_usable(Isa isa);

}  // namespace panonav
