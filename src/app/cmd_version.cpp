// SPDX-License-Identifier: Apache-2.0
// `panonav version` / `panonav --version`: the project version and what this binary was built
// with. Everything here comes from CMake compile definitions set on this file alone (so a new
// version recompiles one file) and from the kernel dispatcher; nothing names a build path or a
// git state, so that two builds of the same sources print the same lines.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app/commands.hpp"
#include "kernels/dispatch.hpp"

#ifndef PANONAV_VERSION
#error "PANONAV_VERSION must come from CMake's project(VERSION)"
#endif

namespace panonav::app {
namespace {

struct Feature {
  const char* name;
  bool on;
};

constexpr Feature kFeatures[] = {
    {"image-io", PANONAV_FEATURE_IMAGE_IO != 0},
    {"yaml", PANONAV_FEATURE_YAML != 0},
    {"libcamera", PANONAV_FEATURE_LIBCAMERA != 0},
    {"systemd", PANONAV_FEATURE_SYSTEMD != 0},
    {"cairo", PANONAV_FEATURE_CAIRO != 0},
};

// The ISAs whose kernels are in this binary: the same architecture test that
// kernels/dispatch.cpp's built_for() makes (it has no public form).
std::string built_isas() {
#if defined(__x86_64__)
  return "scalar avx2 avx512 (int8 also avx512vnni)";
#elif defined(__aarch64__)
  return "scalar neon (int8 also neondot)";
#else
  return "scalar";
#endif
}

std::string usable_isas() {
  std::string s;
  for (kernels::Isa isa : kernels::usable_isas()) {
    if (!s.empty()) s += ' ';
    s += kernels::isa_name(isa);
  }
  for (kernels::IsaExtension ext :
       {kernels::IsaExtension::kAvx512Vnni, kernels::IsaExtension::kNeonDot}) {
    if (kernels::isa_extension_usable(ext)) {
      s += std::string(" (int8 also ") + kernels::isa_extension_name(ext) + ")";
    }
  }
  return s;
}

}  // namespace

const char* program_version() {
  return PANONAV_VERSION;
}

int cmd_version(const Args&) {
  std::printf("panonav %s\n", PANONAV_VERSION);
  std::printf("compiler   %s\n", PANONAV_COMPILER);
  std::printf("build      %s\n", PANONAV_BUILD_TYPE);
  std::string on, off;
  for (const Feature& f : kFeatures) {
    std::string& list = f.on ? on : off;
    list += list.empty() ? "" : " ";
    list += f.name;
  }
  std::printf("features   %s%s%s\n", on.empty() ? "none" : on.c_str(),
              off.empty() ? "" : "; without ", off.c_str());
  std::printf("kernels    %s\n", built_isas().c_str());
  std::printf("this cpu   %s\n", usable_isas().c_str());
  const Result<kernels::Isa> selected = kernels::selected_isa();
  if (selected) {
    const char* env = std::getenv("PANONAV_ISA");
    const bool from_env = env != nullptr && *env != '\0';
    std::printf("selected   %s (%s)\n", kernels::isa_name(*selected),
                from_env ? "PANONAV_ISA" : "the best for this CPU; PANONAV_ISA overrides");
  } else {
    std::printf("selected   none: %s\n", selected.status().to_string().c_str());
  }
  return 0;
}

}  // namespace panonav::app
