// SPDX-License-Identifier: Apache-2.0
#include "cli_args.hpp"

#include <charconv>
#include <cstddef>

namespace panonav::scenegen {
namespace {

template <typename T>
Status parse_number(const std::string& flag, const std::string& text, T lo, T hi, T& out) {
  T v{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end) {
    return invalid_argument(flag + " needs a whole number, got '" + text + "'");
  }
  if (v < lo || v > hi) {
    return invalid_argument(flag + " must be in [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "], got " + text);
  }
  out = v;
  return Status::ok();
}

}  // namespace

Result<CliArgs> parse_cli_args(const std::vector<std::string>& args) {
  CliArgs a;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--help" || flag == "-h") {
      a.help = true;
      continue;
    }
    if (flag == "--bench") {
      a.bench = true;
      continue;
    }
    if (flag == "--photoreal") {
      a.photoreal = true;
      continue;
    }
    if (flag != "--seed" && flag != "--count" && flag != "--width" && flag != "--height" &&
        flag != "--out" && flag != "--threads") {
      return invalid_argument("unknown argument '" + flag + "'");
    }
    if (i + 1 >= args.size()) return invalid_argument(flag + " needs a value");
    const std::string& value = args[++i];
    if (flag == "--seed") {
      PANONAV_RETURN_IF_ERROR(parse_number<std::uint64_t>(flag, value, 0, UINT64_MAX, a.seed));
    } else if (flag == "--count") {
      PANONAV_RETURN_IF_ERROR(parse_number(flag, value, 1, 999999, a.count));
    } else if (flag == "--width") {
      PANONAV_RETURN_IF_ERROR(parse_number(flag, value, 8, 16384, a.width));
    } else if (flag == "--height") {
      PANONAV_RETURN_IF_ERROR(parse_number(flag, value, 4, 8192, a.height));
    } else if (flag == "--threads") {
      PANONAV_RETURN_IF_ERROR(parse_number(flag, value, 1, 256, a.threads));
    } else {
      if (value.empty()) return invalid_argument("--out needs a folder");
      a.out = value;
    }
  }
  if (a.help) return a;
  if (a.width != 2 * a.height) {
    return invalid_argument("--width must be twice --height for an equirectangular panorama, got " +
                            std::to_string(a.width) + " x " + std::to_string(a.height));
  }
  if (!a.bench && a.out.empty()) return invalid_argument("--out DIR is required");
  // Seeds S + i must not wrap around.
  if (a.seed > UINT64_MAX - static_cast<std::uint64_t>(a.count - 1)) {
    return invalid_argument("--seed + --count overflows 64 bits");
  }
  return a;
}

}  // namespace panonav::scenegen
