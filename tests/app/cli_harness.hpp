// SPDX-License-Identifier: Apache-2.0
// What the CLI tests share: the program, the fixture model and image, running a command, and a
// fresh output folder per test name.
#pragma once

#include <filesystem>
#include <string>

#include "common/run_command.hpp"

namespace panonav::cli_test {

inline const std::string kBin = PANONAV_CLI_PATH;
inline const std::string kModel =
    std::string(PANONAV_FIXTURE_DIR) + "/parity/tiny18/model.safetensors";
inline const std::string kImage = std::string(PANONAV_SOURCE_DIR) + "/data/room1.png";

using Outcome = testing::CommandOutcome;

inline Outcome run(const std::string& args) {
  return testing::run_command(kBin + " " + args);
}

// /tmp/<prefix><name>, removed if it was there (the test creates what it needs in it).
inline std::string temp_dir(const std::string& prefix, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (prefix + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

}  // namespace panonav::cli_test
