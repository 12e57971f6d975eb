// SPDX-License-Identifier: Apache-2.0
// The benchmark's furnished room, built in code: a 6 x 4 x 2.7 m shell with a window (glass, a
// sky quad behind it and an area light in its opening), two ceiling panels, about 40 pieces of
// furniture and clutter as boxes and cylinders (about 50 000 triangles in all, as many as the
// catalogue furniture of a generated room), procedural textures, and the robot's body under
// the camera. The seed moves the camera among free places and turns it.
#pragma once

#include <cstdint>

#include "triangle_scene.hpp"

namespace panonav::scenegen::bench {

TriangleScene bench_room(std::uint64_t seed);

}  // namespace panonav::scenegen::bench
