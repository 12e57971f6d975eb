// SPDX-License-Identifier: Apache-2.0
#include "replay/timestamps_file.hpp"

#include <cstdint>
#include <limits>

#include "codecs/file_bytes.hpp"

namespace panonav::replay {
namespace {

// What the message quotes of a bad line: enough to find it, never a whole binary file.
std::string quoted(std::string_view line) {
  constexpr std::size_t kMax = 32;
  std::string q(line.substr(0, kMax));
  for (char& c : q) {
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  }
  return "'" + q + (line.size() > kMax ? "...'" : "'");
}

}  // namespace

Result<std::vector<std::int64_t>> parse_timestamps(std::string_view text, const std::string& name) {
  std::vector<std::int64_t> out;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t end = text.find('\n', pos);
    const std::string_view line =
        text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() : end + 1;
    const std::string where = name + ":" + std::to_string(line_no) + ": ";
    if (line.empty()) return invalid_argument(where + "empty line");
    if (line.back() == '\r') {
      return invalid_argument(where + "carriage return; the file must have Unix line ends");
    }
    std::int64_t v = 0;
    for (char c : line) {
      if (c < '0' || c > '9') {
        return invalid_argument(where + quoted(line) +
                                " is not a whole number of nanoseconds (digits only)");
      }
      const int d = c - '0';
      if (v > (std::numeric_limits<std::int64_t>::max() - d) / 10) {
        return invalid_argument(where + quoted(line) + " is out of range");
      }
      v = v * 10 + d;
    }
    if (!out.empty() && v <= out.back()) {
      return invalid_argument(where + std::to_string(v) + " is not after " +
                              std::to_string(out.back()) + " on line " +
                              std::to_string(line_no - 1));
    }
    out.push_back(v);
  }
  if (out.empty()) return invalid_argument(name + ": no timestamps");
  return out;
}

Result<std::vector<std::int64_t>> read_timestamps_file(const std::string& path) {
  // One decimal timestamp per line: 16 MiB is over half a million frames more than any run.
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes,
                           codecs::read_file_bytes(path, 16u << 20));
  return parse_timestamps(
      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path);
}

}  // namespace panonav::replay
