// SPDX-License-Identifier: Apache-2.0
// Wavefront OBJ geometry and its MTL materials, parsed from bytes. Only what a furniture model
// needs is kept: positions, texture coordinates, faces fan-triangulated (exact for the convex
// faces exporters write; a concave one is approximated), the material of each face, and the
// vertices of `l` lines (SH3D counts them in a model's bounds). Normals are checked but dropped:
// the renderer shades with geometric normals. Two-vertex faces, which some exporters write for
// edges, count as lines. Every index is checked when its face is read, so a model can never make
// a reader index out of bounds; every malformed line is an InvalidArgument naming the file and
// the line.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::scenegen {

struct ObjModel {
  std::vector<float> positions;  // x y z per `v`, the file's units and axes
  std::vector<float> uvs;        // u v per `vt`
  // Three corners per triangle: a position index and a texture-coordinate index (-1: none).
  std::vector<std::uint32_t> corner_positions;
  std::vector<std::int32_t> corner_uvs;
  // Per triangle, an index into material_names ("" for faces before any usemtl).
  std::vector<std::uint32_t> triangle_materials;
  std::vector<std::string> material_names;
  std::vector<std::string> mtllibs;           // as written, relative to the OBJ's folder
  std::vector<std::uint32_t> line_positions;  // position indices used by `l` statements

  std::size_t triangle_count() const { return triangle_materials.size(); }
};

// `text` is the file's bytes (ASCII; names may be in any 8-bit encoding); `name` is used in
// messages ("archive!folder/model.obj").
Result<ObjModel> parse_obj(std::string_view text, const std::string& name);

struct MtlMaterial {
  std::string name;
  // As written: MTL colours are display (sRGB-like) values in [0, 1].
  std::array<float, 3> diffuse{0.8f, 0.8f, 0.8f};   // Kd
  std::array<float, 3> specular{0.0f, 0.0f, 0.0f};  // Ks
  std::array<float, 3> emission{0.0f, 0.0f, 0.0f};  // Ke
  float shininess = 0.0f;                           // Ns
  float opacity = 1.0f;                             // d, or 1 - Tr
  int illum = -1;                                   // -1: not given
  std::string diffuse_map;  // map_Kd's file as written (options removed), "" for none
};

// Later definitions of a name replace earlier ones (see find_material).
Result<std::vector<MtlMaterial>> parse_mtl(std::string_view text, const std::string& name);

// The last material called `name`, or nullptr.
const MtlMaterial* find_material(const std::vector<MtlMaterial>& materials,
                                 const std::string& name);

}  // namespace panonav::scenegen
