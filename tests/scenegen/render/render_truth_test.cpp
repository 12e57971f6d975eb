// SPDX-License-Identifier: Apache-2.0
// The exact ground truth of the photoreal renderer: every pixel's depth and label against the
// analytic distance along that pixel's ray, against the old ray caster on the same room, and
// through glass and on the robot's body.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <numbers>

#include "ray_caster.hpp"
#include "render/bench/mesh_shapes.hpp"
#include "render/photoreal_renderer.hpp"
#include "render_test_scenes.hpp"

namespace panonav::scenegen {
namespace {

using bench::add_box;
using bench::add_grid;
using bench::named_mesh;

using testing::analytic_hit;
using testing::label_of;
using testing::pixel_direction;
using testing::triangles_of_box_room;

// 5 x 4 x 2.6 m with a table-sized box and a low one; the camera tilted and turned, off centre.
Scene furnished_box_room() {
  Camera cam;
  cam.position = {2.2, 1.7, 0.9};
  cam.yaw = 0.7;
  cam.pitch = 0.04;
  cam.roll = -0.03;
  Scene s = empty_room(5.0, 4.0, 2.6, cam);
  s.boxes.push_back({{3.0, 2.2, 0.0}, {4.0, 3.1, 0.75}, kTable, {}});
  s.boxes.push_back({{0.6, 0.5, 0.0}, {1.2, 1.0, 0.4}, kClutter, {}});
  return s;
}

RenderOptions small_options(int width = 128, int height = 64) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  o.samples_per_pixel = 1;
  o.bounce_samples = 1;
  return o;
}

TEST(RenderTruth, EveryDepthIsTheAnalyticDistanceAlongThePixelRay) {
  const Scene room = furnished_box_room();
  const RenderOptions o = small_options();
  auto r = render_photoreal(triangles_of_box_room(room), o);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  const std::array<double, 3> origin = room.camera.position;
  int label_ties = 0;
  for (int v = 0; v < o.height; ++v) {
    for (int u = 0; u < o.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * o.width + u;
      const auto d = pixel_direction(room.camera, u, v, o.width, o.height);
      const auto hit = analytic_hit(room, origin, d);
      ASSERT_NEAR(r->depth[i], hit.t, 1e-4 * hit.t) << "pixel " << u << ", " << v;
      // At an edge between two faces the label may go either way; nowhere else.
      if (hit.runner_up - hit.t < 1e-5 * hit.t) {
        ++label_ties;
        continue;
      }
      ASSERT_EQ(r->labels[i], label_of(room, hit, d)) << "pixel " << u << ", " << v;
      ASSERT_EQ(r->robot_mask[i], 0);
    }
  }
  EXPECT_LT(label_ties, 10);
}

TEST(RenderTruth, AgreesWithTheRayCasterOnTheSameRoom) {
  const Scene room = furnished_box_room();
  const RenderOptions o = small_options(256, 128);
  auto r = render_photoreal(triangles_of_box_room(room), o);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  const Panorama cast = render(room, o.width, o.height);
  int label_differences = 0;
  for (std::size_t i = 0; i < cast.depth.size(); ++i) {
    ASSERT_NEAR(r->depth[i], cast.depth[i], 1e-4 * cast.depth[i]) << "pixel " << i;
    if (r->labels[i] != cast.labels[i]) ++label_differences;
  }
  // Only rays through an edge, where both are right.
  EXPECT_LT(label_differences, 10);
}

TEST(RenderTruth, GlassPassesDepthAndLabelsButNotColour) {
  const Scene room = furnished_box_room();
  TriangleScene scene = triangles_of_box_room(room);
  RenderOptions o = small_options(64, 32);
  o.indirect_filter_radius = 0;
  scene.lights.push_back(
      {{2.0f, 1.5f, 2.5f}, {0.0f, 0.4f, 0.0f}, {0.4f, 0.0f, 0.0f}, {20.0f, 20.0f, 20.0f}});
  auto plain = render_photoreal(scene, o);
  ASSERT_TRUE(plain.is_ok()) << plain.status().to_string();
  // A pane around the camera, 0.3 m away on every side: every ray crosses it.
  SurfaceMaterial glass;
  glass.diffuse = {0.9f, 0.2f, 0.2f};
  glass.opacity = 0.4f;
  scene.materials.push_back(glass);
  TriangleMesh pane = named_mesh("pane", kWindow, false);
  const auto& c = room.camera.position;
  add_box(pane,
          {static_cast<float>(c[0] - 0.3), static_cast<float>(c[1] - 0.3),
           static_cast<float>(c[2] - 0.3)},
          {static_cast<float>(c[0] + 0.3), static_cast<float>(c[1] + 0.3),
           static_cast<float>(c[2] + 0.3)},
          1);
  scene.meshes.push_back(pane);
  auto through = render_photoreal(scene, o);
  ASSERT_TRUE(through.is_ok()) << through.status().to_string();
  EXPECT_EQ(through->depth, plain->depth);
  EXPECT_EQ(through->labels, plain->labels);
  // The colour does change: a reddish pane in front of everything.
  double red = 0.0, green = 0.0;
  for (std::size_t i = 0; i < through->hdr.size(); i += 3) {
    red += through->hdr[i] - plain->hdr[i];
    green += through->hdr[i + 1] - plain->hdr[i + 1];
  }
  EXPECT_GT(red, green);
}

TEST(RenderTruth, RobotBodyIsUnknownAndMasked) {
  const Scene room = furnished_box_room();
  TriangleScene scene = triangles_of_box_room(room);
  TriangleMesh body = named_mesh("robot", kChair, false);
  body.robot_body = true;
  const auto& c = room.camera.position;
  add_box(body, {static_cast<float>(c[0] - 0.25), static_cast<float>(c[1] - 0.25), 0.05f},
          {static_cast<float>(c[0] + 0.25), static_cast<float>(c[1] + 0.25),
           static_cast<float>(c[2] - 0.4)},
          0);
  scene.meshes.push_back(body);
  const RenderOptions o = small_options(64, 32);
  auto r = render_photoreal(scene, o);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  // The bottom row looks (nearly) straight down, onto the body's top 0.4 m below.
  int masked = 0;
  for (int u = 0; u < o.width; ++u) {
    const std::size_t i = static_cast<std::size_t>(o.height - 1) * o.width + u;
    EXPECT_EQ(r->labels[i], kUnknown);
    EXPECT_EQ(r->robot_mask[i], 1);
    EXPECT_NEAR(r->depth[i], 0.4, 0.01);
  }
  for (std::size_t i = 0; i < r->robot_mask.size(); ++i) {
    masked += r->robot_mask[i];
    if (r->robot_mask[i] != 0) {
      EXPECT_EQ(r->labels[i], kUnknown);
    } else {
      EXPECT_NE(r->labels[i], kUnknown);
    }
  }
  // Rows below atan(0.4 / 0.25) = 58 degrees down see it: about a sixth of the image.
  EXPECT_GT(masked, o.width * o.height / 12);
  EXPECT_LT(masked, o.width * o.height / 4);
}

TEST(RenderTruth, MissesAreInfiniteAndUnknown) {
  TriangleScene scene;
  scene.materials.push_back(SurfaceMaterial{});
  TriangleMesh floor = named_mesh("floor", kFloor, false);
  add_grid(floor, {-50, -50, 0}, {100, 0, 0}, {0, 100, 0}, 1, 1, 0);
  scene.meshes.push_back(floor);
  scene.camera.position = {0, 0, 1};
  scene.sky = {0.5f, 0.6f, 0.7f};
  const RenderOptions o = small_options(32, 16);
  auto r = render_photoreal(scene, o);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_TRUE(std::isinf(r->depth[0]));
  EXPECT_EQ(r->labels[0], kUnknown);
  // The top row sees only the sky.
  EXPECT_FLOAT_EQ(r->hdr[0], 0.5f);
  EXPECT_FLOAT_EQ(r->hdr[2], 0.7f);
  const std::size_t bottom = static_cast<std::size_t>(o.height - 1) * o.width;
  EXPECT_NEAR(r->depth[bottom], 1.0 / std::cos(std::numbers::pi * 0.5 / o.height), 1e-5);
  EXPECT_EQ(r->labels[bottom], kFloor);
}

}  // namespace
}  // namespace panonav::scenegen
