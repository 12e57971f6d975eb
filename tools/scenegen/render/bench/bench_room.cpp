// SPDX-License-Identifier: Apache-2.0
#include "render/bench/bench_room.hpp"

#include <cstddef>
#include <numbers>

#include "render/bench/bench_textures.hpp"
#include "render/bench/mesh_shapes.hpp"
#include "rng.hpp"

namespace panonav::scenegen::bench {
namespace {

constexpr float kW = 6.0f, kD = 4.0f, kH = 2.7f;
// The window in the wall y = kD.
constexpr float kWinX0 = 2.2f, kWinX1 = 3.8f, kWinZ0 = 0.9f, kWinZ1 = 2.1f, kWallT = 0.2f;

struct Builder {
  TriangleScene scene;

  std::uint16_t material(std::array<float, 3> diffuse, int texture = -1, float specular = 0.0f,
                         float shininess = 20.0f) {
    SurfaceMaterial m;
    m.diffuse = diffuse;
    m.texture = texture;
    m.specular = specular;
    m.shininess = shininess;
    scene.materials.push_back(m);
    return static_cast<std::uint16_t>(scene.materials.size() - 1);
  }
  int texture(TextureImage t) {
    scene.textures.push_back(std::move(t));
    return static_cast<int>(scene.textures.size() - 1);
  }
  TriangleMesh& mesh(const char* name, Label label, bool obstacle = true) {
    scene.meshes.push_back(named_mesh(name, label, obstacle));
    return scene.meshes.back();
  }
};

struct Materials {
  std::uint16_t floor, wall, ceiling, wood, dark_wood, fabric, metal, white, rug, picture, glass,
      sky, shade, board, books[4], pot, plant, robot;
};

Materials make_materials(Builder& b) {
  Materials m;
  const int planks = b.texture(plank_texture(256, 11));
  const int plaster = b.texture(plaster_texture(128, 12));
  const int fabric = b.texture(fabric_texture(128, 13));
  const int grain = b.texture(grain_texture(128, 14));
  const int rug = b.texture(rug_texture(256, 15));
  const int picture = b.texture(picture_texture(128, 16));
  m.floor = b.material({1.0f, 1.0f, 1.0f}, planks, 0.06f, 30.0f);
  m.wall = b.material({0.85f, 0.8f, 0.72f}, plaster);
  m.ceiling = b.material({0.9f, 0.9f, 0.9f}, plaster);
  m.wood = b.material({1.0f, 1.0f, 1.0f}, grain, 0.2f, 40.0f);
  m.dark_wood = b.material({0.5f, 0.45f, 0.45f}, grain, 0.1f, 30.0f);
  m.fabric = b.material({0.25f, 0.4f, 0.55f}, fabric);
  m.metal = b.material({0.55f, 0.55f, 0.58f}, -1, 0.5f, 60.0f);
  m.white = b.material({0.8f, 0.8f, 0.78f}, -1, 0.1f);
  m.rug = b.material({1.0f, 1.0f, 1.0f}, rug);
  m.picture = b.material({1.0f, 1.0f, 1.0f}, picture, 0.1f, 50.0f);
  m.glass = b.material({0.7f, 0.75f, 0.75f}, -1, 0.6f, 200.0f);
  b.scene.materials[m.glass].opacity = 0.12f;
  m.sky = b.material({0.0f, 0.0f, 0.0f});
  b.scene.materials[m.sky].emission = {2.4f, 2.8f, 3.4f};
  m.shade = b.material({0.9f, 0.85f, 0.7f});
  b.scene.materials[m.shade].emission = {1.6f, 1.3f, 0.9f};
  m.board = b.material({0.92f, 0.92f, 0.9f}, -1, 0.3f, 80.0f);
  const std::array<float, 3> book_colours[4] = {
      {0.5f, 0.1f, 0.08f}, {0.1f, 0.25f, 0.45f}, {0.15f, 0.35f, 0.15f}, {0.7f, 0.6f, 0.35f}};
  for (int i = 0; i < 4; ++i) m.books[i] = b.material(book_colours[i]);
  m.pot = b.material({0.6f, 0.3f, 0.2f});
  m.plant = b.material({0.12f, 0.35f, 0.1f});
  m.robot = b.material({0.15f, 0.15f, 0.17f}, -1, 0.1f, 20.0f);
  return m;
}

void room_shell(Builder& b, const Materials& m) {
  TriangleMesh& floor = b.mesh("floor", kFloor, false);
  add_grid(floor, {0, 0, 0}, {kW, 0, 0}, {0, kD, 0}, 60, 40, m.floor);
  TriangleMesh& ceiling = b.mesh("ceiling", kCeiling, false);
  add_grid(ceiling, {0, 0, kH}, {0, kD, 0}, {kW, 0, 0}, 30, 20, m.ceiling);
  TriangleMesh& walls = b.mesh("walls", kWall);
  // Facing into the room.
  add_grid(walls, {0, 0, 0}, {0, 0, kH}, {kW, 0, 0}, 14, 30, m.wall);    // y = 0
  add_grid(walls, {kW, 0, 0}, {0, 0, kH}, {0, kD, 0}, 14, 20, m.wall);   // x = kW
  add_grid(walls, {0, kD, 0}, {0, 0, kH}, {0, -kD, 0}, 14, 20, m.wall);  // x = 0
  // y = kD around the window opening, then its reveal.
  const auto back = [&](float x0, float x1, float z0, float z1, int nx, int nz) {
    add_grid(walls, {x1, kD, z0}, {0, 0, z1 - z0}, {x0 - x1, 0, 0}, nz, nx, m.wall);
  };
  back(0, kWinX0, 0, kH, 11, 14);
  back(kWinX1, kW, 0, kH, 11, 14);
  back(kWinX0, kWinX1, 0, kWinZ0, 8, 5);
  back(kWinX0, kWinX1, kWinZ1, kH, 8, 3);
  add_grid(walls, {kWinX0, kD, kWinZ0}, {kWinX1 - kWinX0, 0, 0}, {0, kWallT, 0}, 8, 2, m.white);
  add_grid(walls, {kWinX0, kD, kWinZ1}, {0, kWallT, 0}, {kWinX1 - kWinX0, 0, 0}, 2, 8, m.wall);
  add_grid(walls, {kWinX0, kD, kWinZ0}, {0, kWallT, 0}, {0, 0, kWinZ1 - kWinZ0}, 2, 6, m.wall);
  add_grid(walls, {kWinX1, kD, kWinZ0}, {0, 0, kWinZ1 - kWinZ0}, {0, kWallT, 0}, 6, 2, m.wall);
  TriangleMesh& pane = b.mesh("window pane", kWindow, false);
  add_grid(pane, {kWinX0, kD + 0.1f, kWinZ0}, {kWinX1 - kWinX0, 0, 0}, {0, 0, kWinZ1 - kWinZ0}, 1,
           1, m.glass);
  TriangleMesh& sky = b.mesh("sky", kWindow, false);
  add_grid(sky, {kWinX0 - 1, kD + kWallT + 0.05f, kWinZ0 - 1}, {kWinX1 - kWinX0 + 2, 0, 0},
           {0, 0, kWinZ1 - kWinZ0 + 2}, 1, 1, m.sky);
}

void furniture(Builder& b, const Materials& m) {
  {
    TriangleMesh& t = b.mesh("dining table", kTable);
    add_box(t, {2.0f, 2.0f, 0.72f}, {3.4f, 2.9f, 0.77f}, m.wood, 8);
    for (float x : {2.08f, 3.32f}) {
      for (float y : {2.08f, 2.82f}) add_cylinder(t, x, y, 0.035f, 0.0f, 0.72f, m.wood, 32, 6);
    }
  }
  const struct {
    float x, y;
    int side;  // where the back is: 0 -y, 1 +y
  } chairs[4] = {{2.35f, 1.75f, 0}, {3.05f, 1.75f, 0}, {2.35f, 3.15f, 1}, {3.05f, 3.15f, 1}};
  for (const auto& c : chairs) {
    TriangleMesh& ch = b.mesh("chair", kChair);
    add_box(ch, {c.x - 0.22f, c.y - 0.22f, 0.43f}, {c.x + 0.22f, c.y + 0.22f, 0.48f}, m.dark_wood,
            6);
    for (float dx : {-0.19f, 0.19f}) {
      for (float dy : {-0.19f, 0.19f}) {
        add_cylinder(ch, c.x + dx, c.y + dy, 0.02f, 0.0f, 0.43f, m.dark_wood, 24, 4);
      }
    }
    const float by = c.side == 0 ? c.y - 0.22f : c.y + 0.18f;
    add_box(ch, {c.x - 0.22f, by, 0.48f}, {c.x + 0.22f, by + 0.04f, 0.95f}, m.dark_wood, 6);
  }
  {
    TriangleMesh& s = b.mesh("sofa", kSofa);
    add_box(s, {5.1f, 0.8f, 0.05f}, {5.95f, 2.8f, 0.45f}, m.fabric, 10);
    add_box(s, {5.7f, 0.8f, 0.45f}, {5.95f, 2.8f, 0.9f}, m.fabric, 10);
    add_box(s, {5.1f, 0.62f, 0.05f}, {5.95f, 0.8f, 0.65f}, m.fabric, 6);
    add_box(s, {5.1f, 2.8f, 0.05f}, {5.95f, 2.98f, 0.65f}, m.fabric, 6);
    for (float y : {0.68f, 2.92f}) {
      for (float x : {5.18f, 5.87f}) add_cylinder(s, x, y, 0.03f, 0.0f, 0.05f, m.metal, 16, 1);
    }
  }
  {
    TriangleMesh& t = b.mesh("coffee table", kTable);
    add_box(t, {4.3f, 1.3f, 0.38f}, {4.8f, 2.3f, 0.42f}, m.wood, 6);
    add_cylinder(t, 4.55f, 1.8f, 0.06f, 0.0f, 0.38f, m.metal, 32, 4);
  }
  {
    TriangleMesh& bc = b.mesh("bookcase", kBookcase);
    add_box(bc, {0.4f, 0.02f, 0.0f}, {0.43f, 0.37f, 1.9f}, m.wood, 6);
    add_box(bc, {1.57f, 0.02f, 0.0f}, {1.6f, 0.37f, 1.9f}, m.wood, 6);
    add_box(bc, {0.43f, 0.02f, 0.0f}, {1.57f, 0.04f, 1.9f}, m.wood, 6);
    for (int s = 0; s < 5; ++s) {
      const float z = 0.02f + 0.45f * s;
      add_box(bc, {0.43f, 0.04f, z}, {1.57f, 0.37f, z + 0.025f}, m.wood, 4);
    }
    Rng rng(77);
    for (int s = 0; s < 4; ++s) {
      float x = 0.46f;
      const float z = 0.045f + 0.45f * s;
      while (x < 1.5f) {
        const float w = static_cast<float>(rng.uniform(0.025, 0.06));
        const float h = static_cast<float>(rng.uniform(0.22, 0.36));
        add_box(bc, {x, 0.06f, z}, {x + w, static_cast<float>(rng.uniform(0.28, 0.34)), z + h},
                m.books[rng.integer(0, 3)], 1);
        x += w + 0.004f;
      }
    }
  }
  {
    TriangleMesh& sb = b.mesh("sideboard", kClutter);
    add_box(sb, {4.1f, 3.55f, 0.08f}, {5.7f, 3.98f, 0.85f}, m.white, 10);
    for (float x : {4.15f, 5.65f}) {
      for (float y : {3.6f, 3.93f}) add_cylinder(sb, x, y, 0.025f, 0.0f, 0.08f, m.metal, 16, 1);
    }
  }
  {
    TriangleMesh& l = b.mesh("floor lamp", kClutter);
    add_cylinder(l, 5.6f, 3.2f, 0.16f, 0.0f, 0.03f, m.metal, 48, 1);
    add_cylinder(l, 5.6f, 3.2f, 0.015f, 0.03f, 1.45f, m.metal, 16, 8);
    add_cylinder(l, 5.6f, 3.2f, 0.2f, 1.45f, 1.75f, m.shade, 64, 6);
  }
  {
    TriangleMesh& c = b.mesh("column", kColumn);
    add_box(c, {0.05f, 3.2f, 0.0f}, {0.4f, 3.55f, kH}, m.wall, 10);
    TriangleMesh& beam = b.mesh("beam", kBeam);
    add_box(beam, {0.0f, 3.25f, 2.4f}, {kW, 3.5f, kH}, m.wall, 12);
  }
  {
    TriangleMesh& board = b.mesh("whiteboard", kBoard);
    add_box(board, {0.0f, 1.3f, 0.9f}, {0.03f, 2.7f, 1.9f}, m.board, 8);
    TriangleMesh& door = b.mesh("door", kDoor);
    add_box(door, {1.9f, 0.0f, 0.0f}, {2.85f, 0.04f, 2.05f}, m.dark_wood, 8);
    add_cylinder(door, 2.75f, 0.07f, 0.02f, 1.0f, 1.04f, m.metal, 16, 1);
  }
  {
    TriangleMesh& p = b.mesh("picture", kClutter, false);
    add_grid(p, {kW - 0.01f, 1.2f, 1.25f}, {0, 0, 0.6f}, {0, 0.9f, 0}, 2, 2, m.picture, true, 1.0f,
             1.0f);
    TriangleMesh& r = b.mesh("rug", kFloor, false);
    add_grid(r, {3.6f, 0.6f, 0.006f}, {1.4f, 0, 0}, {0, 2.4f, 0}, 8, 8, m.rug, true, 1.0f, 1.0f);
  }
  // Clutter on the floor and on the furniture.
  Rng rng(4242);
  const struct {
    float x, y, z;
  } spots[] = {{0.8f, 1.0f, 0.0f},  {1.2f, 2.6f, 0.0f},   {2.5f, 2.4f, 0.77f},  {3.0f, 2.6f, 0.77f},
               {4.5f, 1.6f, 0.42f}, {4.4f, 3.75f, 0.85f}, {5.3f, 3.75f, 0.85f}, {0.7f, 3.8f, 0.0f},
               {5.5f, 0.3f, 0.0f},  {1.5f, 0.6f, 0.0f},   {2.8f, 3.7f, 0.0f},   {4.0f, 0.4f, 0.0f},
               {3.6f, 3.3f, 0.0f},  {0.9f, 1.8f, 0.0f},   {4.8f, 3.75f, 0.85f}, {2.7f, 2.2f, 0.77f},
               {5.0f, 0.45f, 0.0f}, {1.6f, 3.7f, 0.0f},   {3.3f, 0.5f, 0.0f},   {0.6f, 2.3f, 0.0f}};
  int i = 0;
  for (const auto& s : spots) {
    const bool on_top = s.z > 0.0f;
    const float size =
        static_cast<float>(on_top ? rng.uniform(0.05, 0.12) : rng.uniform(0.1, 0.25));
    const float h = static_cast<float>(on_top ? rng.uniform(0.08, 0.3) : rng.uniform(0.15, 0.6));
    TriangleMesh& c = b.mesh(i % 2 == 0 ? "clutter cylinder" : "clutter box", kClutter);
    const std::uint16_t mat = i % 3 == 0 ? m.pot : (i % 3 == 1 ? m.books[i % 4] : m.white);
    if (i % 2 == 0) {
      add_cylinder(c, s.x, s.y, size, s.z, s.z + h, mat, 64, 8);
      if (i % 4 == 0) {
        add_cylinder(c, s.x, s.y, size * 1.3f, s.z + h, s.z + h + 0.25f, m.plant, 48, 4);
      }
    } else {
      add_box(c, {s.x - size, s.y - size, s.z}, {s.x + size, s.y + size, s.z + h}, mat, 8);
    }
    ++i;
  }
}

struct Pose {
  float x, y, yaw;
};

}  // namespace

TriangleScene bench_room(std::uint64_t seed) {
  Builder b;
  b.scene.seed = seed;
  b.scene.ceiling_height = kH;
  const Materials m = make_materials(b);
  room_shell(b, m);
  furniture(b, m);
  // Two ceiling panels just under the ceiling, emitting downwards (cross(edge_a, edge_b) = -z),
  // and the window's opening on its outer face, emitting into the room.
  const std::array<float, 3> lamp{14.0f, 12.6f, 10.5f};
  b.scene.lights.push_back(
      {{1.4f, 1.3f, kH - 0.005f}, {0.0f, 0.6f, 0.0f}, {0.6f, 0.0f, 0.0f}, lamp});
  b.scene.lights.push_back(
      {{4.0f, 1.3f, kH - 0.005f}, {0.0f, 0.6f, 0.0f}, {0.6f, 0.0f, 0.0f}, lamp});
  const std::array<float, 3> sky{2.4f, 2.8f, 3.4f};
  b.scene.lights.push_back({{kWinX0, kD + kWallT, kWinZ0},
                            {kWinX1 - kWinX0, 0.0f, 0.0f},
                            {0.0f, 0.0f, kWinZ1 - kWinZ0},
                            sky});
  b.scene.sky = sky;

  Rng rng(seed);
  static constexpr Pose kPlaces[] = {{3.9f, 1.0f, 0.0f},
                                     {1.5f, 1.3f, 0.0f},
                                     {4.3f, 2.9f, 0.0f},
                                     {3.0f, 0.9f, 0.0f},
                                     {1.1f, 2.6f, 0.0f}};
  const Pose& p = kPlaces[rng.integer(0, 4)];
  b.scene.camera.position = {p.x + rng.uniform(-0.1, 0.1), p.y + rng.uniform(-0.1, 0.1),
                             rng.uniform(0.55, 0.75)};
  b.scene.camera.yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
  b.scene.camera.pitch = rng.uniform(-0.03, 0.03);
  b.scene.camera.roll = rng.uniform(-0.03, 0.03);
  TriangleMesh& robot = b.mesh("robot body", kUnknown, false);
  robot.robot_body = true;
  const auto cx = static_cast<float>(b.scene.camera.position[0]);
  const auto cy = static_cast<float>(b.scene.camera.position[1]);
  // The body under a mast: the camera sees the body's top ring below about -50 degrees.
  const auto top = static_cast<float>(b.scene.camera.position[2]) - 0.3f;
  add_cylinder(robot, cx, cy, 0.2f, 0.03f, top, m.robot, 48, 2);
  add_cylinder(robot, cx, cy, 0.015f, top, top + 0.22f, m.robot, 16, 2);
  return std::move(b.scene);
}

}  // namespace panonav::scenegen::bench
