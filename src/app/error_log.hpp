// SPDX-License-Identifier: Apache-2.0
// The capture thread's error log: every fault reaches the log with its message, but one that
// repeats (an unplugged camera fails every few milliseconds) is written once a second with the
// count of repeats in between, so the log says what went wrong without flooding the journal.
// One thread only. Messages allocate; this is the error path, never the per-frame one.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace panonav::app {

class ErrorLog {
 public:
  ErrorLog(std::function<void(const char*)> sink, std::int64_t repeat_interval_ns)
      : sink_(std::move(sink)), interval_ns_(repeat_interval_ns) {}

  // Writes "`what`: `message`" now, or counts it if it is the message written last and less
  // than the interval has passed since.
  void report(const char* what, const std::string& message, std::int64_t now_ns);
  // Writes the count of repeats not yet written, if any.
  void flush();

 private:
  void write(const std::string& line);

  std::function<void(const char*)> sink_;
  std::int64_t interval_ns_;
  std::string last_;  // the last line written
  std::int64_t last_at_ns_ = 0;
  std::uint64_t repeats_ = 0;  // of last_, not yet written
};

}  // namespace panonav::app
