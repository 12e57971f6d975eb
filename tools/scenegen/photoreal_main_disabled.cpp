// SPDX-License-Identifier: Apache-2.0
// The build without PANONAV_WITH_PHOTOREAL.
#include <cstdio>

#include "photoreal_main.hpp"

namespace panonav::scenegen {

int photoreal_write(const CliArgs&) {
  std::fputs(
      "panonav-scenegen: --photoreal is not built (configure with PANONAV_WITH_PHOTOREAL=ON"
      " and libembree-dev, libzip-dev installed)\n",
      stderr);
  return 2;
}

int photoreal_bench(const CliArgs& a) {
  return photoreal_write(a);
}

}  // namespace panonav::scenegen
