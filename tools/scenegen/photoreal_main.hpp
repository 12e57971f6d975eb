// SPDX-License-Identifier: Apache-2.0
// panonav-scenegen --photoreal: writing and benchmarking furnished rooms (builds with
// PANONAV_WITH_PHOTOREAL only; the other builds answer that the path is not built).
#pragma once

#include "cli_args.hpp"

namespace panonav::scenegen {

int photoreal_write(const CliArgs& a);
int photoreal_bench(const CliArgs& a);

}  // namespace panonav::scenegen
