// SPDX-License-Identifier: Apache-2.0
// Scenes for the renderer's tests, as triangles and, where the old ray caster can draw them,
// as the same room in its Scene form.
#pragma once

#include <array>
#include <vector>

#include "scene.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen::testing {

// The rectangular room of `scene` (its outline must be an axis-aligned rectangle from
// (0, 0)) with its boxes, as triangle meshes with the same labels; wall patches and cylinders
// are not converted. Every surface a grey Lambertian material, no lights.
TriangleScene triangles_of_box_room(const Scene& scene);

// The unit direction of pixel (u, v), from the equirectangular formulas of ray_caster.hpp,
// computed here independently of the renderer.
std::array<double, 3> pixel_direction(const Camera& camera, int u, int v, int width, int height);

// The first hit of a ray from `o` along `d` with the room [0, w] x [0, d] x [0, h] and the
// boxes: the distance and which of them it is (-1..-6 the room's faces, k >= 0 box k).
struct AnalyticHit {
  double t = 0.0;
  int what = 0;
  double runner_up = 0.0;  // the second-nearest distance, to tell ties at edges
};
AnalyticHit analytic_hit(const Scene& scene, const std::array<double, 3>& o,
                         const std::array<double, 3>& d);

// The label the renderer should give to `what`.
Label label_of(const Scene& scene, const AnalyticHit& hit, const std::array<double, 3>& d);

}  // namespace panonav::scenegen::testing
