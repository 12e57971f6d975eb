// SPDX-License-Identifier: Apache-2.0
// A piece of furniture as triangles in its own frame, and the fitting that puts an OBJ model
// there the way Sweet Home 3D does. SH3D's convention (OBJ models are y-up): centre the model's
// bounding box on the origin, apply the catalogue's modelRotation, centre the rotated box again
// and scale each axis so that the box is width x height x depth (x, y, z); the front then faces
// +z, towards the viewer of SH3D's default view. The frame here is z-up with the front facing
// -y: x = X, y = -Z, z = Y + height / 2, a proper rotation (determinant +1), so nothing is
// mirrored and the triangles' winding is kept.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "assets/obj_model.hpp"
#include "panonav/status.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

// In the furniture's own frame: x along its width, y along its depth, z up, bounding box
// [-w/2, w/2] x [-d/2, d/2] x [0, h] (metres, the catalogue's size), its front (the side a
// person uses: a sofa's seat, a bookcase's shelves) facing -y.
struct FurnitureModel {
  std::vector<TriangleMesh> parts;         // label and obstacle filled in from the entry
  std::vector<SurfaceMaterial> materials;  // parts' `materials` index into this
  std::vector<TextureImage> textures;      // SurfaceMaterial::texture indexes into this
  std::vector<std::string> warnings;       // what was left out (a texture file not found)

  // The memory the model holds, for the asset library's cache bound.
  std::size_t bytes() const;
};

struct FurnitureFit {
  double width_m = 0.0, depth_m = 0.0, height_m = 0.0;  // must be positive
  // SH3D's modelRotation, row-major; applied as p' = M p before the fitting.
  std::optional<std::array<double, 9>> model_rotation;
};

// The triangles of `obj` fitted to `fit`, as one mesh (name, label and obstacle left to the
// caller); triangle t gets material material_of[obj.triangle_materials[t]]. The box is that of
// the vertices faces and lines use, as SH3D's. InvalidArgument if the model has no triangles,
// `fit` is not positive, or material_of is too short.
Result<TriangleMesh> fit_furniture_mesh(const ObjModel& obj, const FurnitureFit& fit,
                                        std::span<const std::uint16_t> material_of);

// The renderer's material for an MTL one whose map_Kd became texture `texture` (-1: none).
// MTL colours are display values, so they are decoded from sRGB to linear. With a texture, Kd
// only tints it: exporters write Kd 0.64 or 0.8 grey beside a texture (Blender's default
// intensity), which SH3D's catalogue models are not meant to be darkened by, so Kd is divided
// by its largest component (a grey becomes white, a tint keeps its hue).
SurfaceMaterial to_surface_material(const MtlMaterial& mtl, int texture);

}  // namespace panonav::scenegen
