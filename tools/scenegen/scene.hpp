// SPDX-License-Identifier: Apache-2.0
// One synthetic indoor scene: a rectilinear room extruded from floor (z = 0) to ceiling, wall
// rectangles (doors, windows, boards), and solid boxes and vertical cylinders. World frame: z up,
// metres. Everything is axis-aligned so that both the ray caster and the exact sector ground
// truth stay closed-form.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace panonav::scenegen {

// docs/FREDSNET.md class order.
enum Label : std::uint8_t {
  kUnknown = 0,
  kBeam = 1,
  kBoard = 2,
  kBookcase = 3,
  kCeiling = 4,
  kChair = 5,
  kClutter = 6,
  kColumn = 7,
  kDoor = 8,
  kFloor = 9,
  kSofa = 10,
  kTable = 11,
  kWall = 12,
  kWindow = 13,
};

// "floor", "chair", ... (docs/FREDSNET.md names).
const char* label_name(Label label);

enum class Texture : std::uint8_t { kPlain, kNoise, kStripes, kChecker, kTiles };

struct Material {
  std::array<float, 3> colour{0.5f, 0.5f, 0.5f};  // linear RGB in [0, 1]
  Texture texture = Texture::kPlain;
  float scale = 1.0f;  // texture period in metres
};

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

// A rectangle on wall segment `wall`: s along the segment from its first vertex, z from the floor.
struct WallPatch {
  int wall = 0;
  double s0 = 0.0, s1 = 0.0, z0 = 0.0, z1 = 0.0;
  Label label = kDoor;
  Material material;
};

struct Box {
  std::array<double, 3> lo{}, hi{};
  Label label = kClutter;
  Material material;
};

// Vertical axis through (cx, cy), from z0 to z1.
struct Cylinder {
  double cx = 0.0, cy = 0.0, radius = 0.1, z0 = 0.0, z1 = 1.0;
  Label label = kClutter;
  Material material;
};

struct Camera {
  std::array<double, 3> position{};  // world frame; z is the height above the floor
  double yaw = 0.0;    // heading of the robot and camera, radians, counter-clockwise from +x
  double pitch = 0.0;  // camera tilt jitter, REP 103 (positive tips the forward axis down)
  double roll = 0.0;
};

struct Scene {
  std::uint64_t seed = 0;
  bool l_shaped = false;
  // Room outline, counter-clockwise seen from above; wall i runs from outline[i] to outline[i+1].
  std::vector<Vec2> outline;
  double ceiling_height = 2.8;
  Material floor_material, ceiling_material, wall_material;
  std::vector<WallPatch> patches;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  Camera camera;
  std::array<double, 3> light{};  // a point light under the ceiling, world frame
};

// A rectangular room [0, width] x [0, depth], nothing in it, camera at `camera`.
Scene empty_room(double width, double depth, double ceiling_height, const Camera& camera);

// True when (x, y) lies strictly inside the outline.
bool inside_outline(const std::vector<Vec2>& outline, double x, double y);

}  // namespace panonav::scenegen
