// SPDX-License-Identifier: Apache-2.0
#include "nav/free_space_config.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "base/file_io.hpp"
#include "nav/free_space_keys.hpp"

namespace panonav::nav {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

// from_chars for float accepts "inf" and "nan"; those are refused by the finite check.
bool parse_float(std::string_view s, float& out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

// Numbers as double, as the YAML reader does, so both readers store the same float.
bool parse_number(std::string_view s, double& out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

bool parse_whole(std::string_view s, double& out) {
  const char* end = s.data() + s.size();
  long long v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), end, v);
  out = static_cast<double>(v);
  return ec == std::errc() && ptr == end;
}

Status apply(FreeSpaceOptions& o, std::string_view key, std::string_view value,
             const std::string& where) {
  const FreeSpaceKey* k = find_free_space_key(key);
  if (k == nullptr) return invalid_argument(where + ": unknown key '" + std::string(key) + "'");
  if (k->type == KeyType::kNumber || k->type == KeyType::kInteger || k->type == KeyType::kLabel) {
    const bool number = k->type == KeyType::kNumber;
    double v = 0.0;
    const bool parsed = number ? parse_number(value, v) : parse_whole(value, v);
    if (!parsed || !free_space_key_in_range(*k, v)) {
      return invalid_argument(where + ": '" + std::string(key) + "' needs " +
                              (number ? "a number " : "an integer ") + free_space_key_range(*k) +
                              ", got '" + std::string(value) + "'");
    }
    set_free_space_key(*k, v, o);
    return Status::ok();
  }
  if (k->type == KeyType::kPath) {
    // The rest of the line, trimmed: a file name may hold spaces, not a '#' (a comment).
    if (value.empty()) {
      return invalid_argument(where + ": '" + std::string(key) + "' needs a file name");
    }
    o.self_mask_image = std::string(value);
    return Status::ok();
  }
  if (key == "footprint") {
    // Vertices as "x,y" pairs separated by spaces.
    Footprint f;
    std::string_view rest = value;
    while (!(rest = trim(rest)).empty()) {
      const auto space = rest.find_first_of(" \t");
      const std::string_view pair = rest.substr(0, space);
      rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space);
      const auto comma = pair.find(',');
      if (f.count == Footprint::kMaxVertices || comma == std::string_view::npos ||
          !parse_float(pair.substr(0, comma), f.xy[static_cast<std::size_t>(f.count)][0]) ||
          !parse_float(pair.substr(comma + 1), f.xy[static_cast<std::size_t>(f.count)][1])) {
        return invalid_argument(
            where + ": 'footprint' needs up to " + std::to_string(Footprint::kMaxVertices) +
            " 'x,y' vertices separated by spaces, got '" + std::string(value) + "'");
      }
      ++f.count;
    }
    o.footprint = f;
    return Status::ok();
  }
  return invalid_argument(where + ": key '" + std::string(key) + "' has no reader");
}

}  // namespace

Result<FreeSpaceOptions> parse_free_space_config(std::string_view text, const std::string& name) {
  FreeSpaceOptions o;
  std::set<std::string, std::less<>> seen;
  int line_no = 0;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line_no;
    const std::string where = name + ":" + std::to_string(line_no);
    if (const auto hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    line = trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) {
      return invalid_argument(where + ": expected 'key = value', got '" + std::string(line) + "'");
    }
    const std::string_view key = trim(line.substr(0, eq));
    const std::string_view value = trim(line.substr(eq + 1));
    if (!seen.insert(std::string(key)).second) {
      return invalid_argument(where + ": key '" + std::string(key) + "' given twice");
    }
    PANONAV_RETURN_IF_ERROR(apply(o, key, value, where));
  }
  if (Status s = validate(o); !s.is_ok()) return invalid_argument(name + ": " + s.message());
  return o;
}

Result<FreeSpaceOptions> read_free_space_config(const std::string& path) {
  // A dozen `key = value` lines make a complete file; 64 KiB refuses a wrong path (a log, an
  // image, /dev/zero) before it is read, as for the daemon's configuration.
  constexpr std::uint64_t kMaxBytes = 64 * 1024;
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, read_input_file(path, kMaxBytes));
  return parse_free_space_config(
      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path);
}

}  // namespace panonav::nav
