// SPDX-License-Identifier: Apache-2.0
#include "nav/free_space_config.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <vector>

#include "base/file_io.hpp"

namespace panonav::nav {
namespace {

constexpr float kDegToRad = static_cast<float>(std::numbers::pi / 180.0);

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

bool parse_int(std::string_view s, int lo, int hi, int& out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && out >= lo && out <= hi;
}

struct FloatKey {
  const char* name;
  float FreeSpaceOptions::*field;
  float scale;
};

constexpr FloatKey kFloatKeys[] = {
    {"mount_height", &FreeSpaceOptions::mount_height_m, 1.0f},
    {"roll_deg", &FreeSpaceOptions::roll_rad, kDegToRad},
    {"pitch_deg", &FreeSpaceOptions::pitch_rad, kDegToRad},
    {"yaw_deg", &FreeSpaceOptions::yaw_rad, kDegToRad},
    {"offset_x", &FreeSpaceOptions::offset_x_m, 1.0f},
    {"offset_y", &FreeSpaceOptions::offset_y_m, 1.0f},
    {"min_obstacle_height", &FreeSpaceOptions::min_obstacle_height_m, 1.0f},
    {"robot_height", &FreeSpaceOptions::robot_height_m, 1.0f},
    {"floor_tolerance", &FreeSpaceOptions::floor_tolerance_m, 1.0f},
    {"depth_error_fraction", &FreeSpaceOptions::depth_error_fraction, 1.0f},
    {"max_range", &FreeSpaceOptions::max_range_m, 1.0f},
    {"percentile", &FreeSpaceOptions::percentile, 1.0f},
    {"temporal_alpha", &FreeSpaceOptions::temporal_alpha, 1.0f},
    {"boundary_percentile", &FreeSpaceOptions::boundary_percentile, 1.0f},
    {"disagreement_ratio", &FreeSpaceOptions::disagreement_ratio, 1.0f},
    {"depth_scale_min", &FreeSpaceOptions::depth_scale_min, 1.0f},
    {"depth_scale_max", &FreeSpaceOptions::depth_scale_max, 1.0f},
    {"depth_scale_alpha", &FreeSpaceOptions::depth_scale_alpha, 1.0f},
    {"scale_horizon_margin_deg", &FreeSpaceOptions::scale_horizon_margin_rad, kDegToRad},
    {"self_mask_depression_deg", &FreeSpaceOptions::self_mask_depression_rad, kDegToRad},
    {"mount_check_angle_deg", &FreeSpaceOptions::mount_check_angle_rad, kDegToRad},
    {"mount_check_height", &FreeSpaceOptions::mount_check_height_m, 1.0f},
};

struct IntKey {
  const char* name;
  int FreeSpaceOptions::*field;
  int lo, hi;
};

constexpr IntKey kIntKeys[] = {
    {"sectors", &FreeSpaceOptions::sectors, 1, 360},
    {"min_valid_pixels", &FreeSpaceOptions::min_valid_pixels, 0, 1 << 27},
    {"min_obstacle_pixels", &FreeSpaceOptions::min_obstacle_pixels, 1, 1 << 27},
    {"min_floor_pixels", &FreeSpaceOptions::min_floor_pixels, 1, 1 << 27},
    {"boundary_gap", &FreeSpaceOptions::boundary_gap_px, 0, 64},
    {"boundary_bridge", &FreeSpaceOptions::boundary_bridge_px, 0, 256},
    {"depth_scale_min_pixels", &FreeSpaceOptions::depth_scale_min_pixels, 3, 1 << 27},
    {"mount_check_frames", &FreeSpaceOptions::mount_check_frames, 1, 100000},
};

Status apply(FreeSpaceOptions& o, std::string_view key, std::string_view value,
             const std::string& where) {
  for (const FloatKey& k : kFloatKeys) {
    if (key != k.name) continue;
    float f = 0.0f;
    if (!parse_float(value, f)) {
      return invalid_argument(where + ": '" + std::string(key) + "' needs a finite number, got '" +
                              std::string(value) + "'");
    }
    o.*(k.field) = f * k.scale;
    return Status::ok();
  }
  for (const IntKey& k : kIntKeys) {
    if (key != k.name) continue;
    int i = 0;
    if (!parse_int(value, k.lo, k.hi, i)) {
      return invalid_argument(where + ": '" + std::string(key) + "' needs an integer in " +
                              std::to_string(k.lo) + ".." + std::to_string(k.hi) + ", got '" +
                              std::string(value) + "'");
    }
    o.*(k.field) = i;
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
  if (key == "on_disagreement") {
    if (value != "unknown" && value != "nearer") {
      return invalid_argument(where + ": 'on_disagreement' needs 'unknown' or 'nearer', got '" +
                              std::string(value) + "'");
    }
    o.disagree_nearer = value == "nearer";
    return Status::ok();
  }
  if (key == "floor_label" || key == "ceiling_label") {
    int i = 0;
    if (!parse_int(value, 0, 255, i)) {
      return invalid_argument(where + ": '" + std::string(key) +
                              "' needs a class index in 0..255, got '" + std::string(value) + "'");
    }
    (key == "floor_label" ? o.floor_label : o.ceiling_label) = static_cast<std::uint8_t>(i);
    return Status::ok();
  }
  return invalid_argument(where + ": unknown key '" + std::string(key) + "'");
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
