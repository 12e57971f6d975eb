// SPDX-License-Identifier: Apache-2.0
// The boxes-and-cylinders Scene as triangles, so that the photoreal renderer and the mesh sector
// truth can be checked against the closed-form ray caster and sectors on the same room.
#pragma once

#include "scene.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

// Cylinders become prisms of `cylinder_sides` faces (their sectors then differ from the exact
// circle by at most radius * (1 - cos(pi / sides))).
TriangleScene scene_to_triangles(const Scene& scene, int cylinder_sides = 64);

}  // namespace panonav::scenegen
