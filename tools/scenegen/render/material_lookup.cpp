// SPDX-License-Identifier: Apache-2.0
#include "render/material_lookup.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "render/film.hpp"

namespace panonav::scenegen {
namespace {

struct SrgbTable {
  float value[256];
  SrgbTable() {
    for (int i = 0; i < 256; ++i) value[i] = srgb_to_linear(static_cast<float>(i) / 255.0f);
  }
};

int wrap(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

// floor(coordinate) as an int, reduced by whole periods first when it would not fit (a
// texture coordinate in the millions: a mesh far from the origin with box projection).
int texel_index(float f, int period) {
  if (std::abs(f) < 1e9f) return static_cast<int>(f);
  return static_cast<int>(std::fmod(f, static_cast<float>(period)));
}

MipTexture::Level half_size(const MipTexture::Level& in) {
  MipTexture::Level out;
  out.width = std::max(1, in.width / 2);
  out.height = std::max(1, in.height / 2);
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  // 2 x 2 boxes; an odd last row or column wraps onto the first, as the texture repeats.
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        float sum = 0.0f;
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx) {
            const int sx = wrap(2 * x + dx, in.width), sy = wrap(2 * y + dy, in.height);
            sum += in.rgb[(static_cast<std::size_t>(sy) * in.width + sx) * 3 + c];
          }
        }
        out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] = 0.25f * sum;
      }
    }
  }
  return out;
}

}  // namespace

MipTexture make_mip_texture(const TextureImage& image) {
  static const SrgbTable srgb;
  MipTexture t;
  MipTexture::Level base;
  base.width = image.width;
  base.height = image.height;
  base.rgb.resize(image.rgb.size());
  for (std::size_t i = 0; i < image.rgb.size(); ++i) base.rgb[i] = srgb.value[image.rgb[i]];
  t.levels.push_back(std::move(base));
  while (t.levels.back().width > 1 || t.levels.back().height > 1) {
    t.levels.push_back(half_size(t.levels.back()));
  }
  // The last level of a non-square texture averages a strip, not the whole; the mean is taken
  // over level 0 instead.
  const MipTexture::Level& l0 = t.levels.front();
  double sum[3] = {0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < l0.rgb.size(); ++i) sum[i % 3] += l0.rgb[i];
  const double n = static_cast<double>(l0.rgb.size() / 3);
  t.mean = {static_cast<float>(sum[0] / n), static_cast<float>(sum[1] / n),
            static_cast<float>(sum[2] / n)};
  return t;
}

Vec3f bilinear_wrap(const MipTexture::Level& level, float s, float t) {
  // Texel centres at half-integers; rows run top to bottom while t runs bottom to top.
  const float x = s * static_cast<float>(level.width) - 0.5f;
  const float y = (1.0f - t) * static_cast<float>(level.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  const int x0 = wrap(texel_index(fx, level.width), level.width);
  const int y0 = wrap(texel_index(fy, level.height), level.height);
  const int x1 = (x0 + 1) % level.width, y1 = (y0 + 1) % level.height;
  const auto at = [&](int xx, int yy) {
    const float* p = &level.rgb[(static_cast<std::size_t>(yy) * level.width + xx) * 3];
    return Vec3f{p[0], p[1], p[2]};
  };
  const Vec3f top = at(x0, y0) * (1.0f - ax) + at(x1, y0) * ax;
  const Vec3f bottom = at(x0, y1) * (1.0f - ax) + at(x1, y1) * ax;
  return top * (1.0f - ay) + bottom * ay;
}

MaterialLookup::MaterialLookup(const TriangleScene& scene, float box_repeats_per_metre)
    : scene_(&scene), box_repeats_(box_repeats_per_metre) {
  // Only textures that a material uses are prepared: a catalogue may bring many.
  std::vector<bool> used(scene.textures.size(), false);
  for (const SurfaceMaterial& m : scene.materials) {
    if (m.texture >= 0) used[m.texture] = true;
  }
  textures_.resize(scene.textures.size());
  for (std::size_t i = 0; i < scene.textures.size(); ++i) {
    if (used[i]) textures_[i] = make_mip_texture(scene.textures[i]);
  }
}

Vec3f MaterialLookup::albedo(const SurfacePoint& p, float footprint) const {
  const SurfaceMaterial& m = material(p);
  const Vec3f diffuse{m.diffuse[0], m.diffuse[1], m.diffuse[2]};
  if (m.texture < 0) return diffuse;
  const MipTexture& t = textures_[m.texture];
  if (footprint <= 0.0f) return diffuse * t.mean;
  return diffuse * texture_at(t, p, footprint);
}

Vec3f MaterialLookup::texture_at(const MipTexture& tex, const SurfacePoint& p,
                                 float footprint) const {
  const TriangleMesh& mesh = scene_->meshes[p.mesh];
  const MipTexture::Level& l0 = tex.levels.front();
  float s = 0.0f, t = 0.0f;
  float texels_per_metre = 0.0f;
  if (!mesh.uvs.empty()) {
    const std::uint32_t* tri = &mesh.indices[3 * static_cast<std::size_t>(p.triangle)];
    const float* uv0 = &mesh.uvs[2 * static_cast<std::size_t>(tri[0])];
    const float* uv1 = &mesh.uvs[2 * static_cast<std::size_t>(tri[1])];
    const float* uv2 = &mesh.uvs[2 * static_cast<std::size_t>(tri[2])];
    const float w0 = 1.0f - p.u - p.v;
    s = w0 * uv0[0] + p.u * uv1[0] + p.v * uv2[0];
    t = w0 * uv0[1] + p.u * uv1[1] + p.v * uv2[1];
    // How much texture a metre of this triangle spans: the square root of the ratio of its
    // area in texels to its area in square metres.
    const auto vertex = [&](std::uint32_t i) {
      const float* q = &mesh.positions[3 * static_cast<std::size_t>(i)];
      return Vec3f{q[0], q[1], q[2]};
    };
    const Vec3f a = vertex(tri[0]);
    const float world = length(cross(vertex(tri[1]) - a, vertex(tri[2]) - a));
    const float du1 = (uv1[0] - uv0[0]) * l0.width, dv1 = (uv1[1] - uv0[1]) * l0.height;
    const float du2 = (uv2[0] - uv0[0]) * l0.width, dv2 = (uv2[1] - uv0[1]) * l0.height;
    const float texels = std::abs(du1 * dv2 - du2 * dv1);
    texels_per_metre = world > 0.0f ? std::sqrt(texels / world) : 0.0f;
  } else {
    const Vec3f n = p.normal;
    const float ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
    if (az >= ax && az >= ay) {
      s = p.position.x;
      t = p.position.y;
    } else if (ax >= ay) {
      s = p.position.y;
      t = p.position.z;
    } else {
      s = p.position.x;
      t = p.position.z;
    }
    s *= box_repeats_;
    t *= box_repeats_;
    texels_per_metre = box_repeats_ * std::sqrt(static_cast<float>(l0.width) * l0.height);
  }
  const float last = static_cast<float>(tex.levels.size() - 1);
  const float lod = std::clamp(std::log2(std::max(footprint * texels_per_metre, 1.0f)), 0.0f, last);
  const int lo = static_cast<int>(lod);
  const float f = lod - static_cast<float>(lo);
  const Vec3f c0 = bilinear_wrap(tex.levels[lo], s, t);
  if (f == 0.0f || lo + 1 >= static_cast<int>(tex.levels.size())) return c0;
  return c0 * (1.0f - f) + bilinear_wrap(tex.levels[lo + 1], s, t) * f;
}

}  // namespace panonav::scenegen
