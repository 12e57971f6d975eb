// SPDX-License-Identifier: Apache-2.0
// Which instruction sets this build and this CPU can run, decided once per process. Kernels are
// chosen from this at start-up (packing), never per call.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "panonav/isa.hpp"
#include "panonav/status.hpp"

namespace panonav::kernels {

// The public enumeration and its names (panonav/isa.hpp), used here under the kernels' names.
using panonav::Isa;
using panonav::isa_name;
using panonav::isa_usable;
using panonav::parse_isa;

// Every usable ISA, best first; always ends with kScalar. Tests iterate it to cover each variant.
std::span<const Isa> usable_isas();

// The best usable ISA of this CPU (ignores PANONAV_ISA).
Isa best_isa();

// Optional extensions within an ISA that only the int8 kernels use. They do not change the
// Isa list above (fp32 has no kernels for them): an int8 kernel tagged (isa, extension) runs
// where both are usable, and the int8 choice falls back to the plain kernels of that ISA.
enum class IsaExtension : std::uint8_t {
  kNone,
  kAvx512Vnni,  // x86-64 AVX-512 VNNI (vpdpbusd) with AVX-512BW and VL
  kNeonDot,     // aarch64 dot-product instructions (sdot, FEAT_DotProd)
};
const char* isa_extension_name(IsaExtension ext);
bool isa_extension_usable(IsaExtension ext);

// best_isa(), unless the environment variable PANONAV_ISA names another: then that one if it is
// usable, or an error that says why not (unknown name, not built for this architecture, or not
// supported by this CPU). Call it at start-up and report the Status.
Result<Isa> selected_isa();

// selected_isa() for code that chooses its loops without a Status to return (the camera-frame
// conversions and resize in src/vision, the fixed-point FFT): PANONAV_ISA is honoured there as
// in the engine, and a value the engine would refuse falls back to kScalar, whose loops run on
// every CPU and give the same bytes as every other variant.
Isa selected_isa_or_scalar();

}  // namespace panonav::kernels
