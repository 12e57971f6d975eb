// SPDX-License-Identifier: Apache-2.0
#include "app/cli_args.hpp"

#include <charconv>
#include <cstddef>

namespace panonav::app {
namespace {

std::string dashed(std::string_view name) {
  return "--" + std::string(name);
}

Result<int> parse_int(const OptionSpec& o, std::string_view s) {
  int v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v < o.min || v > o.max) {
    return invalid_argument(dashed(o.name) + " must be an integer in " + std::to_string(o.min) +
                            ".." + std::to_string(o.max) + ", got '" + std::string(s) + "'");
  }
  return v;
}

std::size_t required_operands(const CommandSpec& spec) {
  std::size_t n = 0;
  for (const OperandSpec& op : spec.operands) n += op.optional ? 0 : 1;
  return n;
}

}  // namespace

const OptionSpec* CommandSpec::find(std::string_view option) const {
  for (const OptionSpec& o : options) {
    if (o.name == option) return &o;
  }
  return nullptr;
}

Result<Args> Args::parse(int argc, char** argv, int first, const CommandSpec& spec) {
  Args a;
  a.spec_ = &spec;
  for (int i = first; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      a.help_ = true;
      return a;
    }
    if (!arg.starts_with("--") || arg == "--") {
      a.positional_.emplace_back(arg);
      continue;
    }
    // --name=value is the same as --name value; only the first '=' splits.
    const std::size_t eq = arg.find('=');
    const std::string_view name = arg.substr(2, eq == std::string_view::npos ? arg.npos : eq - 2);
    const OptionSpec* o = spec.find(name);
    if (o == nullptr) return invalid_argument("unknown option " + dashed(name));
    std::string value;
    if (o->is_flag()) {
      if (eq != std::string_view::npos) {
        return invalid_argument("option " + dashed(name) + " takes no value");
      }
    } else if (eq != std::string_view::npos) {
      value = std::string(arg.substr(eq + 1));
      if (value.empty()) return invalid_argument("option " + dashed(name) + " needs a value");
    } else {
      if (i + 1 >= argc) return invalid_argument("option " + dashed(name) + " needs a value");
      value = argv[++i];
    }
    auto& slot = a.values_[std::string(name)];
    // A second value would otherwise silently win over the first: say so instead.
    if (!slot.empty() && !o->repeatable) {
      return invalid_argument("option " + dashed(name) + " is given more than once");
    }
    slot.push_back(std::move(value));
  }
  return a;
}

Status Args::check_usage() const {
  const std::size_t lo = required_operands(*spec_);
  const std::size_t hi = spec_->operands.size();
  if (positional_.size() < lo || positional_.size() > hi) {
    if (positional_.size() > hi) {
      return invalid_argument("unexpected operand '" + positional_[hi] + "'");
    }
    return invalid_argument("missing operand " +
                            std::string(spec_->operands[positional_.size()].name));
  }
  for (const OptionSpec& o : spec_->options) {
    if (o.required && !has(o.name)) return invalid_argument("missing option " + dashed(o.name));
  }
  return Status::ok();
}

bool Args::flag(std::string_view name) const {
  return has(name);
}

bool Args::has(std::string_view name) const {
  return values_.find(name) != values_.end();
}

std::string Args::get(std::string_view name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second.back();
  const OptionSpec* o = spec_->find(name);
  return o == nullptr ? std::string() : std::string(o->fallback);
}

std::vector<std::string> Args::get_all(std::string_view name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

Result<int> Args::get_int(std::string_view name) const {
  const OptionSpec* o = spec_->find(name);
  if (o == nullptr || !o->is_integer()) {
    return internal_error(dashed(name) + " is not an integer option of '" +
                          std::string(spec_->name) + "'");
  }
  auto it = values_.find(name);
  if (it != values_.end()) return parse_int(*o, it->second.back());
  if (o->fallback.empty()) return internal_error(dashed(name) + " has no default");
  return parse_int(*o, o->fallback);
}

Result<std::optional<Isa>> Args::get_isa(std::string_view name) const {
  const std::string value = get(name);
  if (value.empty()) return std::optional<Isa>();
  Result<Isa> isa = parse_isa(value);
  if (!isa) return invalid_argument(dashed(name) + ": " + isa.status().message());
  return std::optional<Isa>(*isa);
}

Result<int> Args::get_int_or(std::string_view name, int fallback) const {
  const OptionSpec* o = spec_->find(name);
  if (o == nullptr || !o->is_integer()) {
    return internal_error(dashed(name) + " is not an integer option of '" +
                          std::string(spec_->name) + "'");
  }
  auto it = values_.find(name);
  return it == values_.end() ? Result<int>(fallback) : parse_int(*o, it->second.back());
}

Result<EngineOptions> engine_options(const Args& args) {
  EngineOptions o;
  PANONAV_ASSIGN_OR_RETURN(o.threads, args.get_int("threads"));
  PANONAV_ASSIGN_OR_RETURN(o.isa, args.get_isa("isa"));
  return o;
}

}  // namespace panonav::app
