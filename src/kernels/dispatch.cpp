// SPDX-License-Identifier: Apache-2.0
#include "kernels/dispatch.hpp"

#include <array>
#include <cstdlib>
#include <string>

#if defined(__aarch64__) && defined(__linux__)
#include <sys/auxv.h>  // getauxval: the kernel's record of the CPU's features
#ifndef HWCAP_ASIMDDP
#define HWCAP_ASIMDDP (1 << 20)
#endif
#endif

namespace panonav::kernels {
namespace {

struct IsaTable {
  std::array<Isa, 4> list{};
  std::size_t size = 0;
};

bool cpu_has(Isa isa) {
  switch (isa) {
    case Isa::kScalar:
      return true;
#if defined(__x86_64__)
    // __builtin_cpu_supports also checks that the OS saves the wider registers (XGETBV).
    case Isa::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    // BW, VL and DQ too: the int8 pointwise loops use them, and requiring them here keeps
    // one ISA one kernel set (no silent fallback to AVX2 inside an "avx512" run).
    case Isa::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
#if defined(__aarch64__)
    case Isa::kNeon:
      return true;  // Advanced SIMD is mandatory in AArch64
#endif
    default:
      return false;
  }
}

bool built_for(Isa isa) {
  switch (isa) {
    case Isa::kScalar:
      return true;
    case Isa::kAvx2:
    case Isa::kAvx512:
#if defined(__x86_64__)
      return true;
#else
      return false;
#endif
    case Isa::kNeon:
#if defined(__aarch64__)
      return true;
#else
      return false;
#endif
  }
  return false;
}

const IsaTable& table() {
  static const IsaTable t = [] {
    IsaTable r;
    for (Isa isa : {Isa::kAvx512, Isa::kAvx2, Isa::kNeon, Isa::kScalar}) {
      if (built_for(isa) && cpu_has(isa)) r.list[r.size++] = isa;
    }
    return r;
  }();
  return t;
}

}  // namespace

std::span<const Isa> usable_isas() {
  const IsaTable& t = table();
  return {t.list.data(), t.size};
}

Isa best_isa() {
  return usable_isas().front();
}

const char* isa_extension_name(IsaExtension ext) {
  switch (ext) {
    case IsaExtension::kNone:
      return "none";
    case IsaExtension::kAvx512Vnni:
      return "avx512vnni";
    case IsaExtension::kNeonDot:
      return "neondot";
  }
  return "unknown";
}

bool isa_extension_usable(IsaExtension ext) {
  switch (ext) {
    case IsaExtension::kNone:
      return true;
    case IsaExtension::kAvx512Vnni:
#if defined(__x86_64__)
      return isa_usable(Isa::kAvx512) && __builtin_cpu_supports("avx512vnni") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
#else
      return false;
#endif
    case IsaExtension::kNeonDot:
#if defined(__aarch64__) && defined(__linux__)
      return (getauxval(AT_HWCAP) & HWCAP_ASIMDDP) != 0;
#else
      return false;
#endif
  }
  return false;
}

Result<Isa> selected_isa() {
  const char* env = std::getenv("PANONAV_ISA");
  if (env == nullptr || *env == '\0') return best_isa();
  Result<Isa> parsed = parse_isa(env);
  if (!parsed) {
    return invalid_argument("PANONAV_ISA: " + parsed.status().message());
  }
  const Isa isa = *parsed;
  if (!built_for(isa)) {
    return unsupported(std::string("PANONAV_ISA=") + env +
                       ": this build has no kernels for that ISA (wrong architecture)");
  }
  if (!cpu_has(isa)) {
    return unsupported(std::string("PANONAV_ISA=") + env + ": this CPU does not support " +
                       isa_name(isa) + " (best available: " + isa_name(best_isa()) + ")");
  }
  return isa;
}

Isa selected_isa_or_scalar() {
  const Result<Isa> isa = selected_isa();
  return isa ? *isa : Isa::kScalar;
}

}  // namespace panonav::kernels

// The public names of panonav/isa.hpp.
namespace panonav {

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::kScalar:
      return "scalar";
    case Isa::kAvx2:
      return "avx2";
    case Isa::kAvx512:
      return "avx512";
    case Isa::kNeon:
      return "neon";
  }
  return "unknown";
}

Result<Isa> parse_isa(std::string_view name) {
  for (Isa isa : {Isa::kScalar, Isa::kAvx2, Isa::kAvx512, Isa::kNeon}) {
    if (name == isa_name(isa)) return isa;
  }
  return invalid_argument("unknown ISA '" + std::string(name) +
                          "' (expected one of: scalar, avx2, avx512, neon)");
}

bool isa_usable(Isa isa) {
  for (Isa u : kernels::usable_isas()) {
    if (u == isa) return true;
  }
  return false;
}

}  // namespace panonav
