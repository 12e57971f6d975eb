// SPDX-License-Identifier: Apache-2.0
#include "robot_body.hpp"

#include <algorithm>

namespace panonav::scenegen {

RobotBody add_robot_body(Rng& rng, const Camera& camera, SceneAssembler& out) {
  RobotBody b;
  // Half the frames show no body: tripod captures, or a body hidden below the lens.
  if (rng.chance(0.5)) return b;
  const double h = camera.position[2];
  b.base_radius = rng.uniform(0.12, 0.3);
  b.base_height = std::min(rng.uniform(0.1, 0.35), h - 0.08);
  b.mast_radius = rng.uniform(0.012, 0.035);
  SurfaceMaterial m;
  const float grey =
      static_cast<float>(rng.chance(0.7) ? rng.uniform(0.03, 0.2) : rng.uniform(0.5, 0.85));
  m.diffuse = {grey, grey, grey * static_cast<float>(rng.uniform(0.9, 1.1))};
  m.specular = static_cast<float>(rng.uniform(0.0, 0.4));
  const std::uint16_t mat = out.add_material(m);
  TriangleMesh& body = out.add_mesh("robot", kUnknown, false);
  body.robot_body = true;
  // The mast may stand off the base's centre (a camera mounted at the front of the robot).
  const double ox = camera.position[0] + rng.uniform(-0.1, 0.1);
  const double oy = camera.position[1] + rng.uniform(-0.1, 0.1);
  const int sides = rng.chance(0.5) ? 4 : 24;
  add_prism(body, ox, oy, b.base_radius, 0.02, b.base_height, sides, mat);
  const double mast_top = h - 0.05;
  if (mast_top > b.base_height + 0.02) {
    add_prism(body, camera.position[0], camera.position[1], b.mast_radius, b.base_height, mast_top,
              12, mat);
  }
  add_prism(body, camera.position[0], camera.position[1], rng.uniform(0.025, 0.045),
            mast_top - 0.015, mast_top, 16, mat);
  return b;
}

}  // namespace panonav::scenegen
