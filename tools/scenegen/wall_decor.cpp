// SPDX-License-Identifier: Apache-2.0
#include "wall_decor.hpp"

#include <algorithm>
#include <cmath>

namespace panonav::scenegen {

Status add_wall_pictures(Rng& rng, const RoomPlan& p, const AssetLibrary& lib,
                         SceneAssembler& out) {
  const int count = rng.integer(0, 6);
  const int walls = static_cast<int>(p.outline.size());
  const std::size_t patterns = lib.surface_texture_count(SurfaceKind::kAny);
  SurfaceMaterial frame;
  const float f =
      static_cast<float>(rng.chance(0.5) ? rng.uniform(0.05, 0.3) : rng.uniform(0.6, 0.9));
  frame.diffuse = {f, f * 0.95f, f * 0.9f};
  const std::uint16_t frame_mat = out.add_material(frame);
  for (int k = 0; k < count; ++k) {
    const int wall = rng.integer(0, walls - 1);
    const double len = wall_length(p, wall);
    const double w = rng.uniform(0.3, 1.4), h = rng.uniform(0.3, 1.0);
    const double z0 = rng.uniform(1.0, 1.7);
    if (len < w + 0.4 || z0 + h > p.ceiling_height - 0.1) continue;
    const double s0 = rng.uniform(0.2, len - w - 0.2);
    const bool hit = std::any_of(p.openings.begin(), p.openings.end(), [&](const Opening& o) {
      return o.wall == wall && s0 < o.s1 + 0.1 && s0 + w > o.s0 - 0.1;
    });
    if (hit) continue;
    SurfaceMaterial print;
    for (float& c : print.diffuse) c = static_cast<float>(rng.uniform(0.1, 0.9));
    if (patterns > 0 && rng.chance(0.8)) {
      auto tex = lib.load_surface_texture(SurfaceKind::kAny,
                                          static_cast<std::size_t>(rng.next() % patterns));
      if (!tex) return tex.status();
      print.texture = out.add_texture(std::move(*tex));
      print.diffuse = {1.0f, 1.0f, 1.0f};
    }
    const std::uint16_t print_mat = out.add_material(print);
    const Outline2 a = p.outline[static_cast<std::size_t>(wall)];
    const Outline2 b = p.outline[(static_cast<std::size_t>(wall) + 1) % p.outline.size()];
    const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
    const Outline2 n = wall_inward(p, wall);
    const double t = rng.uniform(0.015, 0.04), border = rng.uniform(0.02, 0.06);
    TriangleMesh& m = out.add_mesh("picture", kClutter, true);
    const V3 c0{a.x + s0 * ux, a.y + s0 * uy, z0};
    const V3 c1{a.x + (s0 + w) * ux + t * n.x, a.y + (s0 + w) * uy + t * n.y, z0 + h};
    add_box(m, {std::min(c0[0], c1[0]), std::min(c0[1], c1[1]), z0},
            {std::max(c0[0], c1[0]), std::max(c0[1], c1[1]), z0 + h}, frame_mat);
    // The print on the frame's face, from its far end back, facing into the room (as
    // mesh_builder's walls do), its texture spanning the print once.
    const double pw = w - 2 * border, ph = h - 2 * border;
    if (pw <= 0.05 || ph <= 0.05) continue;
    const double off = t + 0.002;
    const V3 corner{a.x + (s0 + w - border) * ux + off * n.x,
                    a.y + (s0 + w - border) * uy + off * n.y, z0 + border};
    add_quad(m, corner, {-pw * ux, -pw * uy, 0.0}, {0.0, 0.0, ph}, print_mat, std::max(pw, ph));
  }
  return Status::ok();
}

}  // namespace panonav::scenegen
