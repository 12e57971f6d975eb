// SPDX-License-Identifier: Apache-2.0
#include "app/cli_args.hpp"

#include <charconv>

namespace panonav::app {

Result<Args> Args::parse(int argc, char** argv, int first, const std::set<std::string>& valued,
                         const std::set<std::string>& flags) {
  Args a;
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      a.positional_.push_back(arg);
      continue;
    }
    const std::string name = arg.substr(2);
    if (flags.count(name)) {
      a.flags_.insert(name);
    } else if (valued.count(name)) {
      if (i + 1 >= argc) return invalid_argument("option --" + name + " needs a value");
      a.values_[name] = argv[++i];
    } else {
      return invalid_argument("unknown option --" + name);
    }
  }
  return a;
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

Result<int> Args::get_int(const std::string& name, int fallback, int lo, int hi) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  int v = 0;
  const std::string& s = it->second;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v < lo || v > hi) {
    return invalid_argument("--" + name + " must be an integer in " + std::to_string(lo) + ".." +
                            std::to_string(hi) + ", got '" + s + "'");
  }
  return v;
}

}  // namespace panonav::app
