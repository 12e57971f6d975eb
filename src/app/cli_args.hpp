// SPDX-License-Identifier: Apache-2.0
// A small strict command-line parser driven by a declarative table (CommandSpec): positional
// operands and --name VALUE / --name=VALUE / --flag options. An unknown option, a missing value,
// a value given to a flag and a repeated option are errors that name it. The same table prints
// the command's help (cli_help.hpp), so what is accepted and what is documented are one list.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "panonav/engine.hpp"
#include "panonav/isa.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

struct OptionSpec {
  std::string_view name;   // without the leading "--"
  std::string_view value;  // what the value is ("N", "FILE"); empty for a flag
  std::string_view help;   // one line
  // The value used when the option is absent ("" = none); the help shows it as the default.
  std::string_view fallback = {};
  // The default in words, where no fixed value can say it ("best for this CPU").
  std::string_view default_note = {};
  // Integer options: the accepted range (min < max); get_int() enforces it, the help shows it.
  int min = 0, max = 0;
  bool required = false;
  bool repeatable = false;

  bool is_flag() const { return value.empty(); }
  bool is_integer() const { return min < max; }
};

struct OperandSpec {
  std::string_view name;  // "MODEL"
  std::string_view help;
  bool optional = false;  // only trailing operands may be optional
};

struct CommandSpec {
  std::string_view name;
  std::string_view summary;  // one line, for `panonav help`
  std::span<const OperandSpec> operands = {};
  std::span<const OptionSpec> options = {};
  std::string_view details = {};  // a paragraph after the usage line ("" = none)

  const OptionSpec* find(std::string_view option) const;
};

class Args {
 public:
  // Parses argv[first..argc) against `spec`, which must outlive the Args. `-h` or `--help` in
  // an option's place stops parsing with help() set; operand counts and required options are
  // checked by check_usage(), so that help is available whatever else is missing.
  static Result<Args> parse(int argc, char** argv, int first, const CommandSpec& spec);

  // The operand count and every required option; the message says which is missing.
  Status check_usage() const;

  bool help() const { return help_; }
  const CommandSpec& spec() const { return *spec_; }
  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(std::string_view name) const;
  bool has(std::string_view name) const;
  // The value, else the spec's fallback ("" if it has none). Repeatable options: the last.
  std::string get(std::string_view name) const;
  // Every value of a repeatable option, in command-line order.
  std::vector<std::string> get_all(std::string_view name) const;
  // An integer option within its spec's range; absent, the spec's fallback (or `fallback` in
  // the second form, for defaults that depend on other input). Errors name the option.
  Result<int> get_int(std::string_view name) const;
  Result<int> get_int_or(std::string_view name, int fallback) const;
  // An ISA option: absent or "" is unset (PANONAV_ISA, else the best for this CPU).
  Result<std::optional<Isa>> get_isa(std::string_view name) const;

 private:
  const CommandSpec* spec_ = nullptr;
  bool help_ = false;
  std::vector<std::string> positional_;
  std::map<std::string, std::vector<std::string>, std::less<>> values_;  // flags hold ""
};

// The engine options of a command with --threads and --isa.
Result<EngineOptions> engine_options(const Args& args);

}  // namespace panonav::app
