// SPDX-License-Identifier: Apache-2.0
// Texture lookups: texel centres, the bottom-left origin, wrapping, mip means, box projection.
#include "render/material_lookup.hpp"

#include <gtest/gtest.h>

#include "render/bench/mesh_shapes.hpp"
#include "render/film.hpp"

namespace panonav::scenegen {
namespace {

using bench::add_grid;
using bench::named_mesh;

// 2 x 2: top row red, green; bottom row blue, white (sRGB 255 is linear 1).
TextureImage four_texels() {
  return {"four", 2, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255}};
}

TEST(RenderMaterialLookup, TexelCentresAndTheBottomLeftOrigin) {
  const MipTexture t = make_mip_texture(four_texels());
  ASSERT_EQ(t.levels.size(), 2u);
  const auto& l0 = t.levels[0];
  // (0.25, 0.25) is the bottom-left texel's centre: blue.
  const Vec3f blue = bilinear_wrap(l0, 0.25f, 0.25f);
  EXPECT_FLOAT_EQ(blue.x, 0.0f);
  EXPECT_FLOAT_EQ(blue.z, 1.0f);
  const Vec3f green = bilinear_wrap(l0, 0.75f, 0.75f);
  EXPECT_FLOAT_EQ(green.y, 1.0f);
  EXPECT_FLOAT_EQ(green.x, 0.0f);
  // Halfway between red and green along the top row, in linear light.
  const Vec3f mid = bilinear_wrap(l0, 0.5f, 0.75f);
  EXPECT_FLOAT_EQ(mid.x, 0.5f);
  EXPECT_FLOAT_EQ(mid.y, 0.5f);
  // Wrapping: a whole period further is the same place, and the seam between the last and the
  // first column blends them.
  const Vec3f again = bilinear_wrap(l0, 3.25f, -1.75f);
  EXPECT_FLOAT_EQ(again.z, 1.0f);
  const Vec3f across = bilinear_wrap(l0, 0.0f, 0.25f);  // between white (right) and blue (left)
  EXPECT_FLOAT_EQ(across.x, 0.5f);
  EXPECT_FLOAT_EQ(across.z, 1.0f);
  // The mean of the four, and the 1 x 1 level agrees.
  EXPECT_FLOAT_EQ(t.mean.x, 0.5f);
  EXPECT_FLOAT_EQ(t.mean.y, 0.5f);
  EXPECT_FLOAT_EQ(t.mean.z, 0.5f);
  EXPECT_FLOAT_EQ(t.levels[1].rgb[0], 0.5f);
}

TEST(RenderMaterialLookup, MeshesWithoutUvsAreBoxProjected) {
  TriangleScene s;
  s.textures.push_back(four_texels());
  SurfaceMaterial m;
  m.diffuse = {1.0f, 1.0f, 1.0f};
  m.texture = 0;
  s.materials.push_back(m);
  TriangleMesh floor = named_mesh("floor", kFloor, false);
  add_grid(floor, {0, 0, 0}, {4, 0, 0}, {0, 4, 0}, 1, 1, 0);
  s.meshes.push_back(floor);
  const MaterialLookup lookup(s, 1.0f);  // one repeat per metre
  SurfacePoint p;
  p.normal = {0, 0, 1};
  p.position = {2.25f, 3.25f, 0.0f};  // (0.25, 0.25) within its metre: the blue texel
  const Vec3f a = lookup.albedo(p, 0.001f);
  EXPECT_FLOAT_EQ(a.z, 1.0f);
  EXPECT_FLOAT_EQ(a.x, 0.0f);
  // Seen from far, one texel covers less than the footprint: the mip chain averages.
  const Vec3f far = lookup.albedo(p, 10.0f);
  EXPECT_FLOAT_EQ(far.x, 0.5f);
  // Bounces ask for the mean.
  EXPECT_FLOAT_EQ(lookup.albedo(p, 0.0f).y, 0.5f);
}

TEST(RenderMaterialLookup, UvsComeFromTheMesh) {
  TriangleScene s;
  s.textures.push_back(four_texels());
  SurfaceMaterial m;
  m.texture = 0;
  m.diffuse = {1.0f, 1.0f, 1.0f};
  s.materials.push_back(m);
  TriangleMesh quad = named_mesh("picture", kClutter);
  add_grid(quad, {0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 1, 1, 0, /*uvs=*/true);
  s.meshes.push_back(quad);
  const MaterialLookup lookup(s, 1.0f);
  // Triangle 0 is (0,0) (1,0) (1,1) in uv: barycentrics (u, v) weigh vertices 1 and 2.
  SurfacePoint p;
  p.triangle = 0;
  p.u = 0.5f;
  p.v = 0.25f;  // uv = (0.75, 0.25): the bottom-right texel, white
  p.normal = {0, -1, 0};
  const Vec3f a = lookup.albedo(p, 0.001f);
  EXPECT_FLOAT_EQ(a.x, 1.0f);
  EXPECT_FLOAT_EQ(a.y, 1.0f);
  EXPECT_FLOAT_EQ(a.z, 1.0f);
}

}  // namespace
}  // namespace panonav::scenegen
