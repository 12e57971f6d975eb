// SPDX-License-Identifier: Apache-2.0
// The colour's physics: a Lambertian plane under a small area light against the point-light
// formula, lights and sky seen directly, and images that do not depend on the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <numbers>

#include "render/bench/bench_room.hpp"
#include "render/bench/mesh_shapes.hpp"
#include "render/photoreal_renderer.hpp"

namespace panonav::scenegen {
namespace {

using bench::add_grid;
using bench::bench_room;
using bench::named_mesh;

constexpr double kPi = std::numbers::pi;

// A plane of albedo 0.6 under a 4 cm square light 2 m up, facing down; nothing else, black sky.
struct LitPlane {
  TriangleScene scene;
  double albedo = 0.6;
  double light_z = 2.0, side = 0.04, radiance = 5000.0;
  LitPlane() {
    SurfaceMaterial m;
    m.diffuse = {0.6f, 0.6f, 0.6f};
    scene.materials.push_back(m);
    TriangleMesh floor = named_mesh("floor", kFloor, false);
    add_grid(floor, {-20, -20, 0}, {40, 0, 0}, {0, 40, 0}, 4, 4, 0);
    scene.meshes.push_back(floor);
    const auto h = static_cast<float>(side / 2);
    scene.lights.push_back({{-h, -h, static_cast<float>(light_z)},
                            {0.0f, static_cast<float>(side), 0.0f},
                            {static_cast<float>(side), 0.0f, 0.0f},
                            {static_cast<float>(radiance), static_cast<float>(radiance),
                             static_cast<float>(radiance)}});
    scene.camera.position = {0.7, 0.3, 0.9};
  }
  // albedo / pi * I cos / r^2 with I = L A cos (the light's intensity towards the point).
  double expected(double x, double y) const {
    const double dx = -x, dy = -y, dz = light_z;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double cos_both = dz / std::sqrt(r2);  // the same angle at the plane and the light
    const double intensity = radiance * side * side * cos_both;
    return albedo / kPi * intensity * cos_both / r2;
  }
};

// The formula averaged over pixel (u, v), 4 x 4 points of it: what the pixel's jittered
// samples estimate.
double pixel_average(const LitPlane& lit, int u, int v, int width, int height) {
  const auto& c = lit.scene.camera.position;
  double sum = 0.0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      const double az = kPi * (1.0 - 2.0 * (u + (a + 0.5) / 4) / width);
      const double el = kPi / 2 - kPi * (v + (b + 0.5) / 4) / height;
      const double t = c[2] / -std::sin(el);
      sum += lit.expected(c[0] + t * std::cos(el) * std::cos(az),
                          c[1] + t * std::cos(el) * std::sin(az));
    }
  }
  return sum / 16.0;
}

TEST(RenderRadiance, LambertianPlaneMatchesThePointLightFormula) {
  const LitPlane lit;
  RenderOptions o;
  o.width = 128;
  o.height = 64;
  o.samples_per_pixel = 16;
  o.effects = {};
  auto r = render_photoreal(lit.scene, o);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  int checked = 0;
  // From 20 degrees below the horizon down, where a pixel covers little enough floor.
  for (int v = o.height / 2 + 7; v < o.height; ++v) {
    for (int u = 0; u < o.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * o.width + u;
      ASSERT_EQ(r->labels[i], kFloor);
      const double want = pixel_average(lit, u, v, o.width, o.height);
      ASSERT_NEAR(r->hdr[3 * i], want, 0.02 * want) << "pixel " << u << ", " << v;
      ASSERT_FLOAT_EQ(r->hdr[3 * i], r->hdr[3 * i + 1]);
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

TEST(RenderRadiance, ManyLightsAddUpLikeOne) {
  // A 1 cm light split into n identical ones at the same place, each with 1/n of the
  // radiance: whichever is chosen, the floor gets the same light, up to where on the light the
  // sample falls (1 / r^2 changes by up to 0.5 % across it). 3 lights go through the weighted
  // choice, 70 past its table (equal chances).
  LitPlane lit;
  AreaLight& light = lit.scene.lights[0];
  light.corner = {-0.005f, -0.005f, 2.0f};
  light.edge_a = {0.0f, 0.01f, 0.0f};
  light.edge_b = {0.01f, 0.0f, 0.0f};
  RenderOptions o;
  o.width = 64;
  o.height = 32;
  o.samples_per_pixel = 2;
  auto one = render_photoreal(lit.scene, o);
  ASSERT_TRUE(one.is_ok());
  for (int n : {3, 70}) {
    TriangleScene split = lit.scene;
    AreaLight part = split.lights[0];
    for (float& c : part.radiance) c /= static_cast<float>(n);
    split.lights.assign(n, part);
    auto many = render_photoreal(split, o);
    ASSERT_TRUE(many.is_ok());
    // The floor below the horizon (above it the camera sees one of the n lights, not all).
    for (std::size_t i = one->hdr.size() / 2; i < one->hdr.size(); ++i) {
      ASSERT_NEAR(many->hdr[i], one->hdr[i], 0.01f * one->hdr[i]) << n << " lights";
    }
  }
}

TEST(RenderRadiance, TheLightItselfShowsItsRadiance) {
  const LitPlane lit;
  RenderOptions o;
  o.width = 512;
  o.height = 256;
  o.samples_per_pixel = 1;
  o.bounce_samples = 1;
  // Straight up from under the light: the camera right below it.
  TriangleScene scene = lit.scene;
  scene.camera.position = {0.0, 0.0, 1.0};
  auto r = render_photoreal(scene, o);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  // The top row looks within 0.35 degrees of the zenith: inside the 4 cm light 1 m up.
  EXPECT_FLOAT_EQ(r->hdr[0], static_cast<float>(lit.radiance));
  // The light is not a mesh: the truth sees past it.
  EXPECT_TRUE(std::isinf(r->depth[0]));
}

TEST(RenderRadiance, TheSameBitsForOneAndTwoThreads) {
  const TriangleScene scene = bench_room(3);
  RenderOptions o;
  o.width = 64;
  o.height = 32;
  o.effects = random_camera_effects(3);
  o.film = random_film_options(3);
  o.threads = 1;
  auto one = render_photoreal(scene, o);
  o.threads = 2;
  auto two = render_photoreal(scene, o);
  o.threads = 3;
  auto three = render_photoreal(scene, o);
  ASSERT_TRUE(one.is_ok() && two.is_ok() && three.is_ok());
  EXPECT_EQ(one->rgb, two->rgb);
  EXPECT_EQ(one->hdr, two->hdr);
  EXPECT_EQ(one->depth, two->depth);
  EXPECT_EQ(one->labels, two->labels);
  EXPECT_EQ(one->robot_mask, two->robot_mask);
  EXPECT_EQ(one->rgb, three->rgb);
  EXPECT_EQ(one->hdr, three->hdr);
}

TEST(RenderRadiance, TheSeedChangesTheNoiseOnly) {
  TriangleScene scene = bench_room(5);
  RenderOptions o;
  o.width = 64;
  o.height = 32;
  auto a = render_photoreal(scene, o);
  scene.seed += 1;
  auto b = render_photoreal(scene, o);
  ASSERT_TRUE(a.is_ok() && b.is_ok());
  EXPECT_EQ(a->depth, b->depth);
  EXPECT_NE(a->hdr, b->hdr);
  double sum_a = 0.0, sum_b = 0.0;
  for (std::size_t i = 0; i < a->hdr.size(); ++i) {
    sum_a += a->hdr[i];
    sum_b += b->hdr[i];
  }
  EXPECT_NEAR(sum_a, sum_b, 0.05 * sum_a);
}

}  // namespace
}  // namespace panonav::scenegen
