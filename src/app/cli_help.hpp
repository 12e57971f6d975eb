// SPDX-License-Identifier: Apache-2.0
// Usage lines and help pages, printed from the command table (command_specs.hpp) and nothing
// else, so that they list exactly what Args::parse accepts.
#pragma once

#include <cstdio>
#include <string>

#include "app/cli_args.hpp"

namespace panonav::app {

// "panonav infer MODEL IMAGE --out DIR [--threads N] ...": operands, then the required
// options, then the optional ones in brackets.
std::string synopsis(const CommandSpec& spec);

// The usage line, what the command does, each operand and each option with its default.
void print_command_help(const CommandSpec& spec, std::FILE* out);

// Every command with its one-line summary, and how to get more.
void print_overview(std::FILE* out);

}  // namespace panonav::app
