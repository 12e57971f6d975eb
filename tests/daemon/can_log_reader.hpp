// SPDX-License-Identifier: Apache-2.0
// Reads a candump -L log back into frames, counting the lines that do not parse.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "can/can_log_bus.hpp"

namespace panonav_test {

inline std::vector<panonav::CanFrame> read_candump_log(const std::string& path, int* bad) {
  std::ifstream in(path);
  std::vector<panonav::CanFrame> frames;
  *bad = 0;
  for (std::string line; std::getline(in, line);) {
    auto f = panonav::parse_candump_line(line);
    if (f.is_ok()) {
      frames.push_back(*f);
    } else {
      ++*bad;
    }
  }
  return frames;
}

}  // namespace panonav_test
