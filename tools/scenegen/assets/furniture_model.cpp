// SPDX-License-Identifier: Apache-2.0
#include "assets/furniture_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "assets/texture_resample.hpp"

namespace panonav::scenegen {

std::size_t FurnitureModel::bytes() const {
  std::size_t n = sizeof(*this) + materials.size() * sizeof(SurfaceMaterial);
  for (const TriangleMesh& m : parts) {
    n += sizeof(m) + m.name.size() + m.positions.size() * sizeof(float) +
         m.uvs.size() * sizeof(float) + m.indices.size() * sizeof(std::uint32_t) +
         m.materials.size() * sizeof(std::uint16_t);
  }
  for (const TextureImage& t : textures) n += sizeof(t) + t.name.size() + t.rgb.size();
  for (const std::string& w : warnings) n += sizeof(w) + w.size();
  return n;
}

namespace {

using Vec3 = std::array<double, 3>;

struct Bounds {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};
  void add(const Vec3& p) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  Vec3 centre() const { return {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2}; }
};

// SH3D's smallest model extent (ModelManager.getMinimumSize), in model units: a flat model
// stays flat instead of being divided by zero.
constexpr double kMinimumExtent = 0.001;

}  // namespace

Result<TriangleMesh> fit_furniture_mesh(const ObjModel& obj, const FurnitureFit& fit,
                                        std::span<const std::uint16_t> material_of) {
  if (obj.triangle_count() == 0) return invalid_argument("the model has no faces");
  if (!(fit.width_m > 0 && fit.depth_m > 0 && fit.height_m > 0)) {
    return invalid_argument("the furniture size must be positive");
  }
  if (material_of.size() < obj.material_names.size()) {
    return invalid_argument("fewer materials than the model uses");
  }
  const std::size_t vertex_count = obj.positions.size() / 3;
  const std::size_t uv_count = obj.uvs.size() / 2;
  // parse_obj guarantees all this; an ObjModel built by other code is checked the same way.
  const std::size_t corners = obj.corner_positions.size();
  if (corners != 3 * obj.triangle_count() || obj.corner_uvs.size() != corners) {
    return invalid_argument("inconsistent triangle arrays");
  }
  for (std::size_t k = 0; k < corners; ++k) {
    if (obj.corner_positions[k] >= vertex_count ||
        obj.corner_uvs[k] >= static_cast<std::int64_t>(uv_count) || obj.corner_uvs[k] < -1) {
      return invalid_argument("a corner refers to a vertex that does not exist");
    }
  }
  for (const std::uint32_t v : obj.line_positions) {
    if (v >= vertex_count) return invalid_argument("a line refers to a vertex that does not exist");
  }
  for (const std::uint32_t mat : obj.triangle_materials) {
    if (mat >= obj.material_names.size()) return invalid_argument("a material index out of range");
  }
  std::vector<char> used(vertex_count, 0);
  for (const std::uint32_t v : obj.corner_positions) used[v] = 1;
  for (const std::uint32_t v : obj.line_positions) used[v] = 1;
  auto position = [&](std::size_t v) -> Vec3 {
    return {obj.positions[3 * v], obj.positions[3 * v + 1], obj.positions[3 * v + 2]};
  };

  Bounds box;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (used[v]) box.add(position(v));
  }
  const Vec3 c = box.centre();
  std::array<double, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (fit.model_rotation) m = *fit.model_rotation;
  std::vector<Vec3> rotated(vertex_count);
  Bounds rbox;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (!used[v]) continue;
    const Vec3 p = position(v);
    const Vec3 q{p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    rotated[v] = {m[0] * q[0] + m[1] * q[1] + m[2] * q[2], m[3] * q[0] + m[4] * q[1] + m[5] * q[2],
                  m[6] * q[0] + m[7] * q[1] + m[8] * q[2]};
    rbox.add(rotated[v]);
  }
  const Vec3 rc = rbox.centre();
  const Vec3 scale{fit.width_m / std::max(kMinimumExtent, rbox.hi[0] - rbox.lo[0]),
                   fit.height_m / std::max(kMinimumExtent, rbox.hi[1] - rbox.lo[1]),
                   fit.depth_m / std::max(kMinimumExtent, rbox.hi[2] - rbox.lo[2])};

  TriangleMesh mesh;
  const bool has_uvs = std::any_of(obj.corner_uvs.begin(), obj.corner_uvs.end(),
                                   [](std::int32_t t) { return t >= 0; });
  // One output vertex per distinct (position, texture coordinate) pair the corners use.
  std::unordered_map<std::uint64_t, std::uint32_t> vertex_of;
  vertex_of.reserve(obj.corner_positions.size());
  mesh.indices.reserve(obj.corner_positions.size());
  for (std::size_t k = 0; k < obj.corner_positions.size(); ++k) {
    const std::uint32_t v = obj.corner_positions[k];
    const std::int32_t t = obj.corner_uvs[k];
    const std::uint64_t key = (std::uint64_t{v} << 32) | static_cast<std::uint32_t>(t + 1);
    const auto [it, added] =
        vertex_of.emplace(key, static_cast<std::uint32_t>(mesh.positions.size() / 3));
    if (added) {
      const Vec3& q = rotated[v];
      mesh.positions.push_back(static_cast<float>(scale[0] * (q[0] - rc[0])));
      mesh.positions.push_back(static_cast<float>(-scale[2] * (q[2] - rc[2])));
      mesh.positions.push_back(static_cast<float>(scale[1] * (q[1] - rc[1]) + fit.height_m / 2));
      if (has_uvs) {
        const std::size_t ti = t >= 0 ? static_cast<std::size_t>(t) : 0;
        mesh.uvs.push_back(t >= 0 ? obj.uvs[2 * ti] : 0.0f);
        mesh.uvs.push_back(t >= 0 ? obj.uvs[2 * ti + 1] : 0.0f);
      }
    }
    mesh.indices.push_back(it->second);
  }
  mesh.materials.reserve(obj.triangle_count());
  for (const std::uint32_t mat : obj.triangle_materials) mesh.materials.push_back(material_of[mat]);
  return mesh;
}

SurfaceMaterial to_surface_material(const MtlMaterial& mtl, int texture) {
  SurfaceMaterial s;
  std::array<float, 3> kd = mtl.diffuse;
  if (texture >= 0) {
    const float top = std::max({kd[0], kd[1], kd[2]});
    for (float& v : kd) v = top > 0.0f ? v / top : 1.0f;
  }
  for (int i = 0; i < 3; ++i) {
    s.diffuse[i] = srgb_to_linear(std::clamp(kd[i], 0.0f, 1.0f));
    s.emission[i] = srgb_to_linear(std::clamp(mtl.emission[i], 0.0f, 1.0f));
  }
  s.texture = texture;
  // illum 0 and 1 are the MTL models without a highlight.
  const bool highlight = mtl.illum != 0 && mtl.illum != 1;
  const float ks = (mtl.specular[0] + mtl.specular[1] + mtl.specular[2]) / 3.0f;
  s.specular = highlight ? std::clamp(ks, 0.0f, 1.0f) : 0.0f;
  s.shininess = std::clamp(mtl.shininess, 1.0f, 1000.0f);
  s.opacity = std::clamp(mtl.opacity, 0.0f, 1.0f);
  return s;
}

}  // namespace panonav::scenegen
