// SPDX-License-Identifier: Apache-2.0
// The bounce-light filter: it averages along a surface and stops at its edges.
#include "render/indirect_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

namespace panonav::scenegen {
namespace {

constexpr int kW = 64, kH = 8;

// A wall facing the camera, its left half 2 m away and its right half 4 m away; the incoming
// light 1 on the left and 3 on the right, with a +-0.5 checkerboard of "noise" on the left.
ColourParts two_walls() {
  ColourParts g;
  g.width = kW;
  g.height = kH;
  const std::size_t n = kW * kH;
  g.direct.assign(3 * n, 0.0f);
  g.modulation.assign(3 * n, 1.0f);
  g.incoming.resize(3 * n);
  g.incoming_weight.assign(n, 1.0f);
  g.position.resize(3 * n);
  g.normal.resize(3 * n);
  g.camera = {0, 0, 0};
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * kW + u;
      const bool left = u < kW / 2;
      const float x = left ? 2.0f : 4.0f;
      g.position[3 * i] = x;
      g.position[3 * i + 1] = 0.01f * static_cast<float>(u - kW / 2);
      g.position[3 * i + 2] = 0.01f * static_cast<float>(v);
      g.normal[3 * i] = -1.0f;
      g.normal[3 * i + 1] = g.normal[3 * i + 2] = 0.0f;
      const float noise = left ? ((u + v) % 2 == 0 ? 0.5f : -0.5f) : 0.0f;
      for (int c = 0; c < 3; ++c) g.incoming[3 * i + c] = (left ? 1.0f : 3.0f) + noise;
    }
  }
  return g;
}

TEST(RenderIndirectFilter, SmoothsAlongASurfaceAndStopsAtItsEdge) {
  const ColourParts g = two_walls();
  std::vector<float> hdr;
  compose_colour(g, 3, 2, hdr);
  const auto at = [&](int u, int v) { return hdr[(static_cast<std::size_t>(v) * kW + u) * 3]; };
  // Inside the left wall the checkerboard averages out.
  EXPECT_NEAR(at(10, 4), 1.0f, 0.1f);
  EXPECT_NEAR(at(11, 4), 1.0f, 0.1f);
  // Right next to the step nothing of the other wall leaks in (beyond the left's own noise).
  EXPECT_NEAR(at(kW / 2 - 1, 4), 1.0f, 0.3f);
  EXPECT_NEAR(at(kW / 2, 4), 3.0f, 1e-5f);
  // Radius 0: the parts as they came.
  compose_colour(g, 0, 1, hdr);
  EXPECT_FLOAT_EQ(at(10, 4), 1.5f);
  // The same for any thread count.
  std::vector<float> one, two;
  compose_colour(g, 3, 1, one);
  compose_colour(g, 3, 2, two);
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace panonav::scenegen
