// SPDX-License-Identifier: Apache-2.0
// The program as a user runs it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "common/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using panonav::testing::run_command;

const std::string kProgram = PANONAV_SCENEGEN_PATH;

TEST(ScenegenCli, WritesFourFilesPerScene) {
  const fs::path dir = fs::temp_directory_path() / ("scenegen_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto r = run_command(kProgram + " --seed 5 --count 2 --width 64 --height 32 --out " +
                             (dir / "sub").string());
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* stem : {"000000", "000001"}) {
    for (const char* suffix : {"_rgb.png", "_depth.png", "_labels.png", ".json"}) {
      EXPECT_TRUE(fs::exists(dir / "sub" / (std::string(stem) + suffix))) << stem << suffix;
    }
  }
  fs::remove_all(dir);
}

TEST(ScenegenCli, BadArgumentsExitWithUsage) {
  const auto r = run_command(kProgram + " --count 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--out DIR is required"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("usage:"), std::string::npos) << r.out;
  const auto w = run_command(kProgram + " --out x --width 100 --height 100");
  EXPECT_EQ(w.code, 2);
  EXPECT_NE(w.out.find("twice --height"), std::string::npos) << w.out;
}

TEST(ScenegenCli, BenchPrintsTheRate) {
  const auto r = run_command(kProgram + " --bench --count 2 --width 64 --height 32");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("panoramas/s"), std::string::npos) << r.out;
}

}  // namespace
