// SPDX-License-Identifier: Apache-2.0
// The Embree scene: malformed meshes come back as errors naming the mesh, geometry ids map
// back to meshes (empty meshes have none), and Embree's own complaints become a Status.
#include "render/embree_scene.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "render/bench/mesh_shapes.hpp"

namespace panonav::scenegen {
namespace {

using bench::add_box;
using bench::named_mesh;

TriangleScene two_boxes() {
  TriangleScene s;
  s.materials.push_back(SurfaceMaterial{});
  TriangleMesh a = named_mesh("first", kTable);
  add_box(a, {0, 0, 0}, {1, 1, 1}, 0);
  TriangleMesh empty = named_mesh("nothing", kClutter);
  TriangleMesh b = named_mesh("second", kChair);
  add_box(b, {2, 0, 0}, {3, 1, 1}, 0);
  s.meshes = {a, empty, b};
  return s;
}

Status build_status(const TriangleScene& s) {
  auto device = EmbreeDevice::create();
  if (!device) return device.status();
  auto scene = EmbreeScene::build(*device, s);
  return scene.status();
}

TEST(RenderEmbreeScene, MapsGeometriesBackToMeshesSkippingEmptyOnes) {
  auto device = EmbreeDevice::create();
  ASSERT_TRUE(device.is_ok()) << device.status().to_string();
  auto scene = EmbreeScene::build(*device, two_boxes());
  ASSERT_TRUE(scene.is_ok()) << scene.status().to_string();
  EXPECT_EQ(scene->triangle_count(), 24u);
  RTCRayHit rh{};
  rh.ray.org_x = 2.5f;
  rh.ray.org_y = 0.5f;
  rh.ray.org_z = 5.0f;
  rh.ray.dir_z = -1.0f;
  rh.ray.tfar = 100.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene->handle(), &context, &rh);
  ASSERT_NE(rh.hit.geomID, RTC_INVALID_GEOMETRY_ID);
  EXPECT_EQ(scene->mesh_of_geometry(rh.hit.geomID), 2);
  EXPECT_FLOAT_EQ(rh.ray.tfar, 4.0f);
}

TEST(RenderEmbreeScene, MalformedMeshesAreInvalidArgumentsNamingTheMesh) {
  const auto expect_refused = [](const TriangleScene& s, const char* words) {
    const Status st = build_status(s);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << st.to_string();
    EXPECT_NE(st.message().find(words), std::string::npos) << st.message();
  };
  TriangleScene s = two_boxes();
  s.meshes[0].indices[5] = 999;
  expect_refused(s, "first");
  s = two_boxes();
  s.meshes[2].materials.pop_back();
  expect_refused(s, "second");
  s = two_boxes();
  s.meshes[2].materials[0] = 7;
  expect_refused(s, "material 7");
  s = two_boxes();
  s.meshes[0].positions.push_back(1.0f);
  expect_refused(s, "threes");
  s = two_boxes();
  s.meshes[0].uvs = {0.0f, 0.0f};
  expect_refused(s, "uv");
  s = two_boxes();
  s.meshes[0].positions[0] = std::numeric_limits<float>::quiet_NaN();
  expect_refused(s, "finite");
  s = two_boxes();
  s.materials[0].texture = 0;
  expect_refused(s, "texture 0");
  s = two_boxes();
  s.textures.push_back({"broken", 4, 4, std::vector<std::uint8_t>(10)});
  expect_refused(s, "broken");
}

TEST(RenderEmbreeScene, EmbreeErrorsBecomeAStatus) {
  auto device = EmbreeDevice::create();
  ASSERT_TRUE(device.is_ok());
  EXPECT_TRUE(device->check("nothing yet").is_ok());
  // An invalid call: Embree reports it through the callback, check() hands it on.
  RTCGeometry g = rtcNewGeometry(device->handle(), static_cast<RTCGeometryType>(999));
  if (g != nullptr) rtcReleaseGeometry(g);
  const Status st = device->check("a null scene");
  EXPECT_EQ(st.code(), StatusCode::kInternal);
  EXPECT_NE(st.message().find("a null scene"), std::string::npos) << st.message();
  // Taken once: the next check is clean again.
  EXPECT_TRUE(device->check("after").is_ok());
}

}  // namespace
}  // namespace panonav::scenegen
