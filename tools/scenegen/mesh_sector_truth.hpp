// SPDX-License-Identifier: Apache-2.0
// Exact free-space sectors of a triangle scene (the definition of sector_truth.hpp, applied to
// every point of every obstacle triangle): each triangle is cut to the obstacle height band,
// projected onto the floor and cut to the sector's wedge; the nearest point of that convex
// polygon to the robot's axis is the triangle's range in the sector.
#pragma once

#include <vector>

#include "sector_truth.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

// Meshes with `obstacle` false (floor, ceiling, the robot's body) are ignored.
std::vector<SectorTruth> exact_mesh_sectors(const TriangleScene& scene,
                                            const SectorTruthOptions& options);

}  // namespace panonav::scenegen
