// SPDX-License-Identifier: Apache-2.0
// The command line of panonav-scenegen.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::scenegen {

struct CliArgs {
  std::uint64_t seed = 0;
  int count = 1;
  int width = 512;
  int height = 256;
  std::string out;
  bool bench = false;      // time rendering instead of writing files
  bool photoreal = false;  // furnished rooms drawn by Embree (docs/SCENEGEN.md, "Photoreal")
  int threads = 2;         // rendering threads of the photoreal path
  bool help = false;
};

inline constexpr const char* kUsage =
    "usage: panonav-scenegen [--photoreal [--threads T]] --seed S --count N --width W --height H\n"
    "                        --out DIR\n"
    "       panonav-scenegen --bench [--photoreal [--threads T]] [--seed S --count N --width W\n"
    "                        --height H]\n"
    "Scene i (0 <= i < N) has seed S + i and is written as DIR/NNNNNN_{rgb,depth,labels}.png\n"
    "and DIR/NNNNNN.json; W must be 2 H (equirectangular). Defaults: S 0, N 1, 512 x 256.\n"
    "--photoreal: furnished rooms from the Sweet Home 3D catalogues drawn by Embree (T threads,\n"
    "default 2), instead of the closed-form rooms.\n";

Result<CliArgs> parse_cli_args(const std::vector<std::string>& args);

}  // namespace panonav::scenegen
