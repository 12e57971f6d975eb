// SPDX-License-Identifier: Apache-2.0
#include "eval/scene_meta.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>

#include "base/file_io.hpp"
#include "model/json.hpp"

namespace panonav::eval {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

// Looks keys up along a path ("camera" then "height") and says which one is missing or wrong.
class MetaReader {
 public:
  explicit MetaReader(const std::string& name) : name_(name) {}

  Result<const json::Value*> find(const json::Value& obj, const char* parent, const char* key,
                                  json::Kind kind) const {
    const json::Value* v = obj.is_object() ? obj.find(key) : nullptr;
    if (v == nullptr) return data_loss(name_ + ": missing key '" + path(parent, key) + "'");
    if (v->kind() != kind) {
      return data_loss(name_ + ": key '" + path(parent, key) + "' should be " +
                       json::kind_name(kind) + ", found " + json::kind_name(v->kind()));
    }
    return v;
  }

  Result<double> number(const json::Value& obj, const char* parent, const char* key) const {
    PANONAV_ASSIGN_OR_RETURN(const json::Value* v, find(obj, parent, key, json::Kind::kNumber));
    return v->as_double();
  }

  Result<int> integer(const json::Value& obj, const char* parent, const char* key, int lo,
                      int hi) const {
    PANONAV_ASSIGN_OR_RETURN(const json::Value* v, find(obj, parent, key, json::Kind::kNumber));
    const std::optional<std::int64_t> n = v->as_int64();
    if (!n || *n < lo || *n > hi) {
      return data_loss(name_ + ": key '" + path(parent, key) + "' should be a whole number in " +
                       std::to_string(lo) + ".." + std::to_string(hi) + ", found " + v->text());
    }
    return static_cast<int>(*n);
  }

  Status bad(const char* parent, const char* key, const std::string& why) const {
    return data_loss(name_ + ": key '" + path(parent, key) + "' " + why);
  }

 private:
  static std::string path(const char* parent, const char* key) {
    return parent[0] == '\0' ? std::string(key) : std::string(parent) + "." + key;
  }
  const std::string& name_;
};

Status read_truth(const MetaReader& r, const json::Value& sectors, SceneMeta& m) {
  PANONAV_ASSIGN_OR_RETURN(int count, r.integer(sectors, "sectors", "count", 1, kMaxSectors));
  PANONAV_ASSIGN_OR_RETURN(m.min_obstacle_height_m,
                           r.number(sectors, "sectors", "min_obstacle_height"));
  PANONAV_ASSIGN_OR_RETURN(m.robot_height_m, r.number(sectors, "sectors", "robot_height"));
  PANONAV_ASSIGN_OR_RETURN(m.max_range_m, r.number(sectors, "sectors", "max_range"));
  if (!(m.max_range_m > 0)) return r.bad("sectors", "max_range", "should be > 0");
  PANONAV_ASSIGN_OR_RETURN(const json::Value* ranges,
                           r.find(sectors, "sectors", "range_m", json::Kind::kArray));
  PANONAV_ASSIGN_OR_RETURN(const json::Value* states,
                           r.find(sectors, "sectors", "state", json::Kind::kArray));
  const auto n = static_cast<std::size_t>(count);
  if (ranges->items().size() != n) {
    return r.bad("sectors", "range_m",
                 "has " + std::to_string(ranges->items().size()) + " entries, count says " +
                     std::to_string(count));
  }
  if (states->items().size() != n) {
    return r.bad("sectors", "state",
                 "has " + std::to_string(states->items().size()) + " entries, count says " +
                     std::to_string(count));
  }
  m.truth.count = count;
  m.truth.angle_increment_rad = static_cast<float>(kTwoPi / count);
  for (std::size_t i = 0; i < n; ++i) {
    const json::Value& range = ranges->items()[i];
    const json::Value& state = states->items()[i];
    if (!range.is_number() || range.as_double() < 0) {
      return r.bad("sectors", "range_m", "entry " + std::to_string(i) + " is not a number >= 0");
    }
    Sector& s = m.truth.sectors[i];
    s.range_m = static_cast<float>(range.as_double());
    if (state.is_string() && state.text() == "free") {
      s.state = SectorState::kFree;
    } else if (state.is_string() && state.text() == "obstacle") {
      s.state = SectorState::kObstacle;
    } else if (state.is_string() && state.text() == "unknown") {
      s.state = SectorState::kUnknown;
    } else {
      return r.bad("sectors", "state",
                   "entry " + std::to_string(i) + " is not \"free\", \"obstacle\" or \"unknown\"");
    }
  }
  return Status::ok();
}

}  // namespace

Result<SceneMeta> parse_scene_meta(std::string_view text, const std::string& name) {
  auto root = json::parse(text);
  if (!root) return data_loss(name + ": not valid JSON: " + root.status().message());
  const MetaReader r(name);
  SceneMeta m;
  PANONAV_ASSIGN_OR_RETURN(m.width, r.integer(*root, "", "width", 1, 1 << 16));
  PANONAV_ASSIGN_OR_RETURN(m.height, r.integer(*root, "", "height", 1, 1 << 16));
  PANONAV_ASSIGN_OR_RETURN(const json::Value* camera,
                           r.find(*root, "", "camera", json::Kind::kObject));
  PANONAV_ASSIGN_OR_RETURN(m.camera_height_m, r.number(*camera, "camera", "height"));
  if (!(m.camera_height_m > 0)) return r.bad("camera", "height", "should be > 0");
  PANONAV_ASSIGN_OR_RETURN(m.pitch_rad, r.number(*camera, "camera", "pitch"));
  PANONAV_ASSIGN_OR_RETURN(m.roll_rad, r.number(*camera, "camera", "roll"));
  PANONAV_ASSIGN_OR_RETURN(const json::Value* sectors,
                           r.find(*root, "", "sectors", json::Kind::kObject));
  PANONAV_RETURN_IF_ERROR(read_truth(r, *sectors, m));
  return m;
}

Result<SceneMeta> read_scene_meta(const std::string& path) {
  // A scene's ground truth is a few KB (72 sectors and the camera); 1 MiB is far beyond one.
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, read_input_file(path, 1 << 20));
  return parse_scene_meta(std::string(bytes.begin(), bytes.end()), path);
}

}  // namespace panonav::eval
