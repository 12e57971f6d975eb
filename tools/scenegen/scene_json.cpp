// SPDX-License-Identifier: Apache-2.0
#include "scene_json.hpp"

#include "json_text.hpp"

namespace panonav::scenegen {

void append_sectors_json(JsonText& j, const SectorTruthOptions& o,
                         const std::vector<SectorTruth>& sectors) {
  j << "  \"sectors\": {\"count\": " << u(o.sectors)
    << ", \"min_obstacle_height\": " << o.min_obstacle_height_m
    << ", \"robot_height\": " << o.robot_height_m << ", \"max_range\": " << o.max_range_m
    << ",\n    \"range_m\": [";
  for (std::size_t i = 0; i < sectors.size(); ++i) j << (i ? ", " : "") << sectors[i].range_m;
  j << "],\n    \"state\": [";
  for (std::size_t i = 0; i < sectors.size(); ++i) {
    j << (i ? ", " : "") << (sectors[i].obstacle ? "\"obstacle\"" : "\"free\"");
  }
  j << "]}\n";
}

std::string scene_json(const Scene& s, int width, int height, const SectorTruthOptions& o,
                       const std::vector<SectorTruth>& sectors) {
  JsonText j;
  const Camera& c = s.camera;
  j << "{\n  \"seed\": " << s.seed << ",\n  \"width\": " << u(width)
    << ",\n  \"height\": " << u(height)
    << ",\n  \"depth_encoding\": {\"units_per_metre\": 512, \"invalid\": 65535},\n";
  j << "  \"camera\": {\"position\": [" << c.position[0] << ", " << c.position[1] << ", "
    << c.position[2] << "], \"height\": " << c.position[2] << ", \"yaw\": " << c.yaw
    << ", \"pitch\": " << c.pitch << ", \"roll\": " << c.roll << "},\n";
  j << "  \"room\": {\"shape\": \"" << (s.l_shaped ? "L" : "rectangle")
    << "\", \"ceiling_height\": " << s.ceiling_height << ", \"outline\": [";
  for (std::size_t i = 0; i < s.outline.size(); ++i) {
    j << (i ? ", [" : "[") << s.outline[i].x << ", " << s.outline[i].y << "]";
  }
  j << "], \"boxes\": " << u(s.boxes.size()) << ", \"cylinders\": " << u(s.cylinders.size())
    << ", \"wall_patches\": " << u(s.patches.size()) << "},\n";
  append_sectors_json(j, o, sectors);
  j << "}\n";
  return j.take();
}

}  // namespace panonav::scenegen
