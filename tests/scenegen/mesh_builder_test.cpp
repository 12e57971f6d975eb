// SPDX-License-Identifier: Apache-2.0
// The shell builder's surfaces: areas, facing and holes worked out by hand.
#include "mesh_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace panonav::scenegen {
namespace {

struct Totals {
  double area = 0.0;
  V3 normal_sum{};  // area-weighted
};

Totals totals(const TriangleMesh& m) {
  Totals t;
  for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    double p[3][3];
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) p[k][c] = m.positions[3 * m.indices[i + k] + c];
    }
    const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    t.area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int c = 0; c < 3; ++c) t.normal_sum[c] += 0.5 * n[c];
  }
  return t;
}

TEST(MeshBuilder, AWallWithADoorAndAWindowHasTheirAreaCutOutAndFacesLeftOfItsDirection) {
  TriangleMesh m;
  // 5 m along +x, 2.5 m high; door 1 x 2, window 1.5 x 1: 12.5 - 2 - 1.5 = 9 m^2.
  add_wall(m, {0, 0}, {5, 0}, 2.5, {{0.5, 1.5, 0.0, 2.0}, {2.5, 4.0, 1.0, 2.0}}, 0);
  const Totals t = totals(m);
  EXPECT_NEAR(t.area, 9.0, 1e-5);
  // Left of +x is +y: the inside of a counter-clockwise room whose first wall runs along y = 0.
  EXPECT_NEAR(t.normal_sum[1], 9.0, 1e-5);
  EXPECT_NEAR(t.normal_sum[0], 0.0, 1e-5);
  EXPECT_EQ(m.materials.size() * 3, m.indices.size());
  EXPECT_EQ(m.uvs.size() / 2, m.positions.size() / 3);
}

TEST(MeshBuilder, AnLShapedFloorCoversItsAreaFacingUpAndItsCeilingFacesDown) {
  const std::vector<Outline2> l{{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 3}, {0, 3}};  // 8 + 2 m^2
  TriangleMesh floor, ceiling;
  add_rectilinear_floor(floor, l, 0.0, true, 0);
  add_rectilinear_floor(ceiling, l, 2.5, false, 0);
  EXPECT_NEAR(totals(floor).area, 10.0, 1e-5);
  EXPECT_NEAR(totals(floor).normal_sum[2], 10.0, 1e-5);
  EXPECT_NEAR(totals(ceiling).normal_sum[2], -10.0, 1e-5);
}

TEST(MeshBuilder, ABoxIsClosedAndAPrismApproachesItsCylinder) {
  TriangleMesh box;
  add_box(box, {0, 0, 0}, {1, 2, 3}, 0);
  const Totals tb = totals(box);
  EXPECT_NEAR(tb.area, 2 * (1 * 2 + 2 * 3 + 1 * 3), 1e-5);
  for (double c : tb.normal_sum) EXPECT_NEAR(c, 0.0, 1e-5);  // closed: normals cancel
  TriangleMesh prism;
  add_prism(prism, 0, 0, 1.0, 0.0, 1.0, 256, 0);
  // Side 2 pi r h plus two caps pi r^2, less the polygon's shortfall (under 0.1 % at 256 sides).
  EXPECT_NEAR(totals(prism).area, 4 * 3.14159265358979, 0.01);
  for (double c : totals(prism).normal_sum) EXPECT_NEAR(c, 0.0, 1e-4);
}

}  // namespace
}  // namespace panonav::scenegen
