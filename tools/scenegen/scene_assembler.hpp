// SPDX-License-Identifier: Apache-2.0
// Builds a TriangleScene piece by piece: materials and textures are appended once and referred
// to by index, furniture models are placed with a yaw and a position.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "assets/asset_library.hpp"
#include "mesh_builder.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

class SceneAssembler {
 public:
  explicit SceneAssembler(TriangleScene& scene) : s_(scene) {}

  int add_texture(TextureImage image);
  std::uint16_t add_material(const SurfaceMaterial& m);
  // A new, empty mesh (the reference stays valid until the next call).
  TriangleMesh& add_mesh(const std::string& name, Label label, bool obstacle);
  // The model's parts turned by `yaw` (radians, counter-clockwise seen from above) about its own
  // vertical axis and moved to `at` (the centre of its footprint on the floor, plus elevation).
  void place_model(const FurnitureModel& model, const std::string& name, Label label, double yaw,
                   const V3& at);
  // A light and the emitting quad a camera sees (a lamp panel, a window's sky).
  void add_light(const AreaLight& light) { s_.lights.push_back(light); }

  TriangleScene& scene() { return s_; }

 private:
  TriangleScene& s_;
  // A model placed again (the chairs around a table) shares its first placement's materials and
  // textures: one copy to build and one mip chain to filter per scene.
  std::map<const FurnitureModel*, std::pair<int, std::uint16_t>> placed_;
};

}  // namespace panonav::scenegen
