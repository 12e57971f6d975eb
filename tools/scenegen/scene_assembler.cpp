// SPDX-License-Identifier: Apache-2.0
#include "scene_assembler.hpp"

#include <cmath>
#include <utility>

namespace panonav::scenegen {

int SceneAssembler::add_texture(TextureImage image) {
  s_.textures.push_back(std::move(image));
  return static_cast<int>(s_.textures.size()) - 1;
}

std::uint16_t SceneAssembler::add_material(const SurfaceMaterial& m) {
  s_.materials.push_back(m);
  return static_cast<std::uint16_t>(s_.materials.size() - 1);
}

TriangleMesh& SceneAssembler::add_mesh(const std::string& name, Label label, bool obstacle) {
  TriangleMesh& m = s_.meshes.emplace_back();
  m.name = name;
  m.label = label;
  m.obstacle = obstacle;
  return m;
}

void SceneAssembler::place_model(const FurnitureModel& model, const std::string& name, Label label,
                                 double yaw, const V3& at) {
  auto [it, first] = placed_.try_emplace(&model, static_cast<int>(s_.textures.size()),
                                         static_cast<std::uint16_t>(s_.materials.size()));
  const std::uint16_t material_base = it->second.second;
  if (first) {
    const int texture_base = it->second.first;
    for (const TextureImage& t : model.textures) s_.textures.push_back(t);
    for (SurfaceMaterial m : model.materials) {
      if (m.texture >= 0) m.texture += texture_base;
      s_.materials.push_back(m);
    }
  }
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (const TriangleMesh& part : model.parts) {
    TriangleMesh& m = add_mesh(name, label, part.obstacle);
    m.positions.resize(part.positions.size());
    for (std::size_t i = 0; i + 2 < part.positions.size(); i += 3) {
      const double x = part.positions[i], y = part.positions[i + 1];
      m.positions[i] = static_cast<float>(at[0] + c * x - s * y);
      m.positions[i + 1] = static_cast<float>(at[1] + s * x + c * y);
      m.positions[i + 2] = static_cast<float>(at[2] + part.positions[i + 2]);
    }
    m.uvs = part.uvs;
    m.indices = part.indices;
    m.materials.resize(part.materials.size());
    for (std::size_t i = 0; i < part.materials.size(); ++i) {
      m.materials[i] = static_cast<std::uint16_t>(material_base + part.materials[i]);
    }
  }
}

}  // namespace panonav::scenegen
