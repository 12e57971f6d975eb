// SPDX-License-Identifier: Apache-2.0
// Every panonav command's operands and options, in one table: main.cpp parses each command's
// arguments with it and the help is printed from it, so an option cannot be accepted without
// being documented (or documented without being accepted). The tests read it too.
#pragma once

#include <span>
#include <string_view>

#include "app/cli_args.hpp"

namespace panonav::app {

// In the order `panonav help` lists them.
std::span<const CommandSpec> command_specs();
// nullptr if there is no such command.
const CommandSpec* find_command_spec(std::string_view name);

}  // namespace panonav::app
