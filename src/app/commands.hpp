// SPDX-License-Identifier: Apache-2.0
// The subcommands of the panonav program; each returns the process exit code.
#pragma once

#include "panonav/status.hpp"

namespace panonav::app {

int cmd_infer(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_sectors(int argc, char** argv);
int cmd_eval(int argc, char** argv);
int cmd_record(int argc, char** argv);
int cmd_replay(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_calibrate(int argc, char** argv);

// Prints "panonav: <status>" to stderr and returns 1.
int fail(const Status& status);
// Prints "usage: <text>" to stderr and returns 2.
int usage(const char* text);

}  // namespace panonav::app
