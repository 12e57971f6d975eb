// SPDX-License-Identifier: Apache-2.0
// Surface colour at a hit: the material's albedo times its texture, looked up in linear light
// with bilinear filtering between texels and linear filtering between mip levels, the level
// chosen from the pixel's footprint on the surface so that a far floor does not shimmer.
// Texture coordinates come from the mesh; a mesh without them is textured by box projection
// (the world coordinates of the plane its triangle faces most), so that walls and boxes built
// without uvs still show their pattern at a fixed scale.
#pragma once

#include <cstdint>
#include <vector>

#include "render/vec3.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

// One texture in linear light, with its mip chain (level 0 the image itself, each next level
// half the size, down to 1 x 1).
struct MipTexture {
  struct Level {
    int width = 0, height = 0;
    std::vector<float> rgb;
  };
  std::vector<Level> levels;
  Vec3f mean;  // the 1 x 1 level
};

struct SurfacePoint {
  int mesh = 0;
  unsigned triangle = 0;
  float u = 0.0f, v = 0.0f;  // Embree's barycentrics: weights of vertices 1 and 2
  Vec3f position;
  Vec3f normal;  // geometric, unit length, facing the incoming ray
};

class MaterialLookup {
 public:
  // `box_repeats_per_metre`: texture repeats per metre of a box-projected surface.
  MaterialLookup(const TriangleScene& scene, float box_repeats_per_metre);

  const SurfaceMaterial& material(const SurfacePoint& p) const {
    return scene_->materials[scene_->meshes[p.mesh].materials[p.triangle]];
  }
  // The albedo (diffuse times texture) where the surface is seen over `footprint` metres.
  // footprint <= 0 asks for the texture's mean, which indirect bounces use: they average over
  // a large area anyway.
  Vec3f albedo(const SurfacePoint& p, float footprint) const;

 private:
  Vec3f texture_at(const MipTexture& t, const SurfacePoint& p, float footprint) const;
  const TriangleScene* scene_;
  float box_repeats_;
  std::vector<MipTexture> textures_;
};

// Exposed for tests: a bilinear, wrapping lookup of level `level` at (s, t), texture
// coordinates with (0, 0) at the image's bottom-left corner.
Vec3f bilinear_wrap(const MipTexture::Level& level, float s, float t);
MipTexture make_mip_texture(const TextureImage& image);

}  // namespace panonav::scenegen
