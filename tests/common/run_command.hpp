// SPDX-License-Identifier: Apache-2.0
// Runs a program as a user would from a shell, for the command-line tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace panonav::testing {

struct CommandOutcome {
  int code;         // exit status, or -1 if it did not exit normally
  std::string out;  // stdout and stderr together
};

inline CommandOutcome run_command(const std::string& command_line) {
  const std::string cmd = command_line + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 512> buf;
  while (p != nullptr && fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int status = p != nullptr ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace panonav::testing
