// SPDX-License-Identifier: Apache-2.0
#include "vision/fisheye_calibration.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <system_error>

#include "base/file_io.hpp"

namespace panonav {
namespace {

enum class Kind { kInteger, kReal };

struct Key {
  const char* name;
  Kind kind;
};

// The file's keys, in the order the documentation lists them.
constexpr Key kKeys[] = {
    {"image_width", Kind::kInteger}, {"image_height", Kind::kInteger},
    {"lens0.center_x", Kind::kReal}, {"lens0.center_y", Kind::kReal},
    {"lens0.radius", Kind::kReal},   {"lens0.fov_deg", Kind::kReal},
    {"lens1.center_x", Kind::kReal}, {"lens1.center_y", Kind::kReal},
    {"lens1.radius", Kind::kReal},   {"lens1.fov_deg", Kind::kReal},
    {"lens1.yaw_deg", Kind::kReal},  {"lens1.pitch_deg", Kind::kReal},
    {"lens1.roll_deg", Kind::kReal},
};
constexpr int kKeyCount = static_cast<int>(std::size(kKeys));

// Larger sensor images are treated as typing mistakes.
constexpr int kMaxImageSide = 1 << 15;
// The relative rotation corrects assembly tolerances, not a different rig.
constexpr double kMaxRotationDeg = 45.0;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Where the value of real-valued key number `key` (an index into kKeys) goes.
double* real_field(FisheyeCalibration& c, int key) {
  switch (key) {
    case 2:
      return &c.lens[0].center_x;
    case 3:
      return &c.lens[0].center_y;
    case 4:
      return &c.lens[0].radius;
    case 5:
      return &c.lens[0].fov_deg;
    case 6:
      return &c.lens[1].center_x;
    case 7:
      return &c.lens[1].center_y;
    case 8:
      return &c.lens[1].radius;
    case 9:
      return &c.lens[1].fov_deg;
    case 10:
      return &c.yaw_deg;
    case 11:
      return &c.pitch_deg;
    case 12:
      return &c.roll_deg;
    default:
      return nullptr;
  }
}

std::string at(std::string_view name, int line, const char* key) {
  return std::string(name) + ":" + std::to_string(line) + ": key '" + key + "'";
}

Status check_lens(const FisheyeLens& l, int index, const FisheyeCalibration& c,
                  std::string_view name) {
  const std::string p = std::string(name) + ": lens" + std::to_string(index) + ".";
  if (!(l.fov_deg > 0.0 && l.fov_deg < 360.0)) {
    return invalid_argument(p + "fov_deg " + std::to_string(l.fov_deg) + " is not in (0, 360)");
  }
  if (!(l.radius > 0.0 && l.radius <= 2.0 * std::max(c.image_width, c.image_height))) {
    return invalid_argument(p + "radius " + std::to_string(l.radius) +
                            " is not in (0, twice the larger image side]");
  }
  if (!(l.center_x >= -0.5 && l.center_x <= c.image_width - 0.5)) {
    return invalid_argument(p + "center_x " + std::to_string(l.center_x) +
                            " lies outside the image");
  }
  if (!(l.center_y >= -0.5 && l.center_y <= c.image_height - 0.5)) {
    return invalid_argument(p + "center_y " + std::to_string(l.center_y) +
                            " lies outside the image");
  }
  return Status::ok();
}

Status validate_named(const FisheyeCalibration& c, std::string_view name) {
  if (c.image_width < 2 || c.image_width > kMaxImageSide || c.image_height < 2 ||
      c.image_height > kMaxImageSide) {
    return invalid_argument(std::string(name) + ": image size " + std::to_string(c.image_width) +
                            "x" + std::to_string(c.image_height) + " is not in [2, " +
                            std::to_string(kMaxImageSide) + "]");
  }
  for (int i = 0; i < 2; ++i) PANONAV_RETURN_IF_ERROR(check_lens(c.lens[i], i, c, name));
  const double rotations[] = {c.yaw_deg, c.pitch_deg, c.roll_deg};
  const char* names[] = {"yaw_deg", "pitch_deg", "roll_deg"};
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(rotations[i]) <= kMaxRotationDeg)) {
      return invalid_argument(std::string(name) + ": lens1." + names[i] + " " +
                              std::to_string(rotations[i]) + " is not in [-45, 45]");
    }
  }
  return Status::ok();
}

}  // namespace

Status validate_fisheye_calibration(const FisheyeCalibration& calibration) {
  return validate_named(calibration, "fisheye calibration");
}

Result<FisheyeCalibration> parse_fisheye_calibration(std::string_view text, std::string_view name) {
  FisheyeCalibration c;
  int seen_on[kKeyCount] = {};  // line of each key's first appearance, 0 = not yet
  int line_no = 0;
  while (!text.empty()) {
    ++line_no;
    const std::size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view() : text.substr(eol + 1);
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    line = trim(line);
    if (line.empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) {
      return invalid_argument(std::string(name) + ":" + std::to_string(line_no) +
                              ": expected 'key = value'");
    }
    const std::string_view key = trim(line.substr(0, eq));
    const std::string_view value = trim(line.substr(eq + 1));
    int k = 0;
    while (k < kKeyCount && key != kKeys[k].name) ++k;
    if (k == kKeyCount) {
      return invalid_argument(std::string(name) + ":" + std::to_string(line_no) +
                              ": unknown key '" + std::string(key) + "'");
    }
    if (seen_on[k] != 0) {
      return invalid_argument(at(name, line_no, kKeys[k].name) + " repeats line " +
                              std::to_string(seen_on[k]));
    }
    seen_on[k] = line_no;
    const char* first = value.data();
    const char* last = value.data() + value.size();
    if (kKeys[k].kind == Kind::kInteger) {
      int v = 0;
      const auto [end, ec] = std::from_chars(first, last, v);
      if (value.empty() || ec != std::errc() || end != last) {
        return invalid_argument(at(name, line_no, kKeys[k].name) + ": '" + std::string(value) +
                                "' is not an integer");
      }
      (k == 0 ? c.image_width : c.image_height) = v;
    } else {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(first, last, v);
      if (value.empty() || ec != std::errc() || end != last || !std::isfinite(v)) {
        return invalid_argument(at(name, line_no, kKeys[k].name) + ": '" + std::string(value) +
                                "' is not a finite number");
      }
      *real_field(c, k) = v;
    }
  }
  for (int k = 0; k < kKeyCount; ++k) {
    if (seen_on[k] == 0) {
      return invalid_argument(std::string(name) + ": key '" + kKeys[k].name + "' is missing");
    }
  }
  PANONAV_RETURN_IF_ERROR(validate_named(c, name));
  return c;
}

Result<FisheyeCalibration> load_fisheye_calibration(const std::string& path) {
  // Calibration files are a few hundred bytes; anything past 64 KiB is not one.
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, read_input_file(path, 65536));
  return parse_fisheye_calibration(std::string(bytes.begin(), bytes.end()), path);
}

}  // namespace panonav
