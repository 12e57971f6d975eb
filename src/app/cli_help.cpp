// SPDX-License-Identifier: Apache-2.0
#include "app/cli_help.hpp"

#include <cctype>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "app/command_specs.hpp"

namespace panonav::app {
namespace {

constexpr std::size_t kColumn = 26;  // where descriptions start
constexpr std::size_t kWidth = 100;  // the repository's line length, for wrapped paragraphs

// Joins pieces by appending: GCC 12 misreads `"literal" + std::string` (a -Wrestrict false
// positive that -Werror would turn into a failed build).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string s;
  for (std::string_view p : parts) s.append(p);
  return s;
}

std::string option_term(const OptionSpec& o) {
  return o.is_flag() ? cat({"--", o.name}) : cat({"--", o.name, " ", o.value});
}

// "(1..256; default: 1)", "(required)": the range, the default and whether it repeats.
std::string option_tail(const OptionSpec& o) {
  std::string t;
  const auto add = [&t](std::string_view part) { t += cat({t.empty() ? "" : "; ", part}); };
  if (o.is_integer()) add(cat({std::to_string(o.min), "..", std::to_string(o.max)}));
  if (o.required) {
    add("required");
  } else if (!o.fallback.empty()) {
    add(cat({"default: ", o.fallback}));
  } else if (!o.default_note.empty()) {
    add(cat({"default: ", o.default_note}));
  }
  if (o.repeatable) add("may be repeated");
  return t.empty() ? t : cat({" (", t, ")"});
}

// Greedy word wrap of `text` into lines of at most `width` bytes; a longer word stands alone.
std::vector<std::string> wrap(std::string_view text, std::size_t width) {
  std::vector<std::string> lines;
  std::string line;
  while (!text.empty()) {
    const std::size_t sp = text.find(' ');
    const std::string_view word = text.substr(0, sp);
    text = sp == std::string_view::npos ? std::string_view() : text.substr(sp + 1);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(std::move(line));
      line.clear();
    }
    if (!line.empty()) line += ' ';
    line += word;
  }
  if (!line.empty()) lines.push_back(std::move(line));
  return lines;
}

// A term and its description from kColumn on, wrapped there; a long term gets its own line.
void print_row(std::FILE* out, std::string_view term, std::string_view text) {
  const std::string left = cat({"  ", term});
  bool first = left.size() + 1 < kColumn;
  if (!first) std::fprintf(out, "%s\n", left.c_str());
  for (const std::string& line : wrap(text, kWidth - kColumn)) {
    std::fprintf(out, "%-*s%s\n", static_cast<int>(kColumn), first ? left.c_str() : "",
                 line.c_str());
    first = false;
  }
}

void print_paragraph(std::FILE* out, std::string_view text) {
  for (const std::string& line : wrap(text, kWidth)) std::fprintf(out, "%s\n", line.c_str());
}

}  // namespace

std::string synopsis(const CommandSpec& spec) {
  std::string s = cat({"panonav ", spec.name});
  for (const OperandSpec& op : spec.operands) {
    s += op.optional ? cat({" [", op.name, "]"}) : cat({" ", op.name});
  }
  for (const OptionSpec& o : spec.options) {
    if (o.required) s += cat({" ", option_term(o)});
  }
  for (const OptionSpec& o : spec.options) {
    if (!o.required) s += cat({" [", option_term(o), "]"});
  }
  return s;
}

void print_command_help(const CommandSpec& spec, std::FILE* out) {
  std::fprintf(out, "usage: %s\n\n", synopsis(spec).c_str());
  std::string about(spec.summary);
  if (!about.empty()) {
    about[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(about[0])));
  }
  about += ".";
  if (!spec.details.empty()) about += cat({" ", spec.details});
  print_paragraph(out, about);
  if (!spec.operands.empty()) {
    std::fprintf(out, "\noperands:\n");
    for (const OperandSpec& op : spec.operands) {
      print_row(out, op.name, cat({op.help, op.optional ? " (optional)" : ""}));
    }
  }
  std::fprintf(out, "\noptions:\n");
  for (const OptionSpec& o : spec.options) {
    print_row(out, option_term(o), cat({o.help, option_tail(o)}));
  }
  print_row(out, "-h, --help", "print this help and exit");
  if (spec.options.empty()) return;
  bool repeatable = false;
  for (const OptionSpec& o : spec.options) repeatable = repeatable || o.repeatable;
  std::fprintf(out, "\nA value may also be written --name=VALUE. %s\n",
               repeatable ? "Only options marked so may be given more than once."
                          : "No option may be given more than once.");
}

void print_overview(std::FILE* out) {
  std::fprintf(out, "usage: panonav COMMAND [OPERANDS] [OPTIONS]\n\ncommands:\n");
  for (const CommandSpec& c : command_specs()) {
    print_row(out, c.name, c.summary);
  }
  std::fprintf(out,
               "\n'panonav help COMMAND' (or 'panonav COMMAND --help') lists a command's "
               "operands and options.\n'panonav --version' prints the version and the build.\n");
}

}  // namespace panonav::app
