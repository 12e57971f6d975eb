// SPDX-License-Identifier: Apache-2.0
// The panonav program: finds the command in command_specs(), parses its arguments against that
// entry, answers -h/--help from it, and hands the checked arguments to the command.
#include <cstdio>
#include <string>
#include <string_view>

#include "app/cli_help.hpp"
#include "app/command_specs.hpp"
#include "app/commands.hpp"

namespace panonav::app {
namespace {

int cmd_help(const Args& args) {
  if (args.positional().empty()) {
    print_overview(stdout);
    return 0;
  }
  const std::string& name = args.positional()[0];
  const CommandSpec* spec = find_command_spec(name);
  if (spec == nullptr) {
    std::fprintf(stderr, "panonav: help: unknown command '%s' (see 'panonav help')\n",
                 name.c_str());
    return 2;
  }
  print_command_help(*spec, stdout);
  return 0;
}

struct Handler {
  std::string_view name;
  int (*run)(const Args&);
};

// Every entry of command_specs() needs one; a missing one is reported, not a crash.
constexpr Handler kHandlers[] = {
    {"infer", cmd_infer},     {"bench", cmd_bench},     {"sectors", cmd_sectors},
    {"mask", cmd_mask},       {"eval", cmd_eval},       {"calibrate", cmd_calibrate},
    {"inspect", cmd_inspect}, {"record", cmd_record},   {"replay", cmd_replay},
    {"run", cmd_run},         {"version", cmd_version}, {"help", cmd_help},
};

const Handler* find_handler(std::string_view name) {
  for (const Handler& h : kHandlers) {
    if (h.name == name) return &h;
  }
  return nullptr;
}

}  // namespace

int fail(const Status& status) {
  std::fprintf(stderr, "panonav: %s\n", status.to_string().c_str());
  return 1;
}

int usage_error(const Status& why, const CommandSpec& spec) {
  std::fprintf(stderr, "panonav: %s\nusage: %s\n(every option: panonav help %.*s)\n",
               why.message().c_str(), synopsis(spec).c_str(), static_cast<int>(spec.name.size()),
               spec.name.data());
  return 2;
}

}  // namespace panonav::app

int main(int argc, char** argv) {
  using namespace panonav::app;
  if (argc < 2) {
    print_overview(stderr);
    return 2;
  }
  std::string_view name = argv[1];
  if (name == "-h" || name == "--help") name = "help";
  if (name == "--version") name = "version";
  const CommandSpec* spec = find_command_spec(name);
  if (spec == nullptr) {
    std::fprintf(stderr, "panonav: unknown command '%s' (see 'panonav help')\n", argv[1]);
    return 2;
  }
  const Handler* handler = find_handler(name);
  if (handler == nullptr) {
    return fail(panonav::internal_error("command '" + std::string(name) + "' has no handler"));
  }
  auto args = Args::parse(argc, argv, 2, *spec);
  if (!args) return fail(args.status());
  if (args->help()) {
    print_command_help(*spec, stdout);
    return 0;
  }
  if (panonav::Status s = args->check_usage(); !s.is_ok()) return usage_error(s, *spec);
  return handler->run(*args);
}
