// SPDX-License-Identifier: Apache-2.0
// Where the committed vision fixtures live (written by tests/fixtures/vision/make_golden.py).
#pragma once

#include <string>

namespace panonav::testing {

inline std::string vision_fixture(const std::string& relative) {
  return std::string(PANONAV_FIXTURE_DIR) + "/vision/" + relative;
}

}  // namespace panonav::testing
