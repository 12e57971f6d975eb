// SPDX-License-Identifier: Apache-2.0
#include "app/error_log.hpp"

namespace panonav::app {

void ErrorLog::report(const char* what, const std::string& message, std::int64_t now_ns) {
  std::string line = std::string(what) + ": " + message;
  if (line == last_ && now_ns - last_at_ns_ < interval_ns_) {
    ++repeats_;
    return;
  }
  flush();
  write(line);
  last_ = std::move(line);
  last_at_ns_ = now_ns;
}

void ErrorLog::flush() {
  if (repeats_ == 0) return;
  write("(the last error repeated " + std::to_string(repeats_) + " more time(s))");
  repeats_ = 0;
}

void ErrorLog::write(const std::string& line) {
  if (sink_) sink_(line.c_str());
}

}  // namespace panonav::app
