// SPDX-License-Identifier: Apache-2.0
// A small strict command-line parser: positional arguments and --name VALUE / --flag options;
// an unknown option or a missing value is an error that names it.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::app {

class Args {
 public:
  // `valued` options take a value, `flags` do not.
  static Result<Args> parse(int argc, char** argv, int first, const std::set<std::string>& valued,
                            const std::set<std::string>& flags);

  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& name) const { return flags_.count(name) != 0; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback) const;
  // Integer option in [lo, hi]; an unparsable or out-of-range value is an error naming it.
  Result<int> get_int(const std::string& name, int fallback, int lo, int hi) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace panonav::app
