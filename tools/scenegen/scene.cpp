// SPDX-License-Identifier: Apache-2.0
#include "scene.hpp"

#include <cstddef>

namespace panonav::scenegen {

const char* label_name(Label label) {
  static constexpr const char* kNames[] = {"unknown", "beam",    "board",  "bookcase", "ceiling",
                                           "chair",   "clutter", "column", "door",     "floor",
                                           "sofa",    "table",   "wall",   "window"};
  return label <= kWindow ? kNames[label] : "unknown";
}

Scene empty_room(double width, double depth, double ceiling_height, const Camera& camera) {
  Scene s;
  s.outline = {{0.0, 0.0}, {width, 0.0}, {width, depth}, {0.0, depth}};
  s.ceiling_height = ceiling_height;
  s.floor_material = {{0.45f, 0.35f, 0.25f}, Texture::kPlain, 1.0f};
  s.ceiling_material = {{0.9f, 0.9f, 0.9f}, Texture::kPlain, 1.0f};
  s.wall_material = {{0.8f, 0.78f, 0.72f}, Texture::kPlain, 1.0f};
  s.camera = camera;
  s.light = {width / 2, depth / 2, ceiling_height - 0.1};
  return s;
}

bool inside_outline(const std::vector<Vec2>& outline, double x, double y) {
  // Even-odd crossing test; points on an edge may land either side, which the callers avoid by
  // keeping margins.
  bool inside = false;
  const std::size_t n = outline.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = outline[i];
    const Vec2& b = outline[j];
    if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace panonav::scenegen
