// SPDX-License-Identifier: Apache-2.0
// The subcommands of the panonav program; each returns the process exit code. main.cpp has
// parsed their arguments against their entry of command_specs() and checked the operand count
// and the required options (Args::check_usage), so a command reads them without re-checking.
#pragma once

#include "app/cli_args.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

int cmd_infer(const Args& args);
int cmd_bench(const Args& args);
int cmd_sectors(const Args& args);
int cmd_mask(const Args& args);
int cmd_eval(const Args& args);
int cmd_calibrate(const Args& args);
int cmd_inspect(const Args& args);
int cmd_record(const Args& args);
int cmd_replay(const Args& args);
int cmd_run(const Args& args);
int cmd_version(const Args& args);
// "0.1.0": the project version this program was built as.
const char* program_version();

// Prints "panonav: <status>" to stderr and returns 1.
int fail(const Status& status);
// Prints "panonav: <why>" and the command's usage line to stderr and returns 2.
int usage_error(const Status& why, const CommandSpec& spec);

}  // namespace panonav::app
