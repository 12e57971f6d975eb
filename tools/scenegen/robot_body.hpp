// SPDX-License-Identifier: Apache-2.0
// The robot under its 360 camera, as the camera sees it at the nadir: a base and a mast
// (panonav mask makes the self mask of a real one; docs/SECTORS.md). Drawn, never labelled.
#pragma once

#include "rng.hpp"
#include "scene_assembler.hpp"

namespace panonav::scenegen {

struct RobotBody {
  double base_radius = 0.0;  // 0: no body in view (a camera on a tripod seen from far above)
  double base_height = 0.0;
  double mast_radius = 0.0;
};

// Random body for a camera at `camera` (its position is the lens centre); returns its size so
// that the furniture keeps clear of it.
RobotBody add_robot_body(Rng& rng, const Camera& camera, SceneAssembler& out);

}  // namespace panonav::scenegen
