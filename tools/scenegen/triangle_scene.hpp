// SPDX-License-Identifier: Apache-2.0
// A scene as triangles: what the furnished-room generator builds (room shell, furniture meshes
// from the Sweet Home 3D catalogues, the robot's body), what the Embree renderer draws and what
// the exact sector truth measures. World frame: z up, metres, floor at z = 0 (as scene.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "scene.hpp"

namespace panonav::scenegen {

// An 8-bit sRGB image, rows top to bottom; texture coordinate (0, 0) is the bottom-left corner
// (the OBJ convention) and coordinates wrap (repeat).
struct TextureImage {
  std::string name;  // where it came from, for messages
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // height x width x 3
};

struct SurfaceMaterial {
  std::array<float, 3> diffuse{0.5f, 0.5f, 0.5f};  // linear RGB albedo in [0, 1]
  int texture = -1;       // into TriangleScene::textures; multiplies diffuse and emission; -1 none
  float specular = 0.0f;  // 0 matte .. 1 mirror-like highlight strength (Phong-style)
  float shininess = 20.0f;
  float opacity = 1.0f;  // < 1: glass (a window pane); rays pass, depth and labels do not stop
  std::array<float, 3> emission{0.0f, 0.0f, 0.0f};  // linear radiance (lamp shades, sky quads)
};

// One object: its triangles in the world frame, one label for all of them (docs/FREDSNET.md
// class order). `obstacle` is false for surfaces the robot drives on or under (floor, ceiling,
// window panes, the robot's own body): the sector truth ignores them.
struct TriangleMesh {
  std::string name;
  Label label = kClutter;
  bool obstacle = true;
  bool robot_body = false;  // drawn and labelled kUnknown in the label image, masked downstream
  std::vector<float> positions;          // 3 per vertex
  std::vector<float> uvs;                // 2 per vertex, or empty
  std::vector<std::uint32_t> indices;    // 3 per triangle
  std::vector<std::uint16_t> materials;  // one per triangle: index into TriangleScene::materials
};

// A rectangular emitter (ceiling lamp panel, a window's opening to the sky): the points
// corner + a * edge_a + b * edge_b for a, b in [0, 1]; it emits on the side of
// cross(edge_a, edge_b).
struct AreaLight {
  std::array<float, 3> corner{}, edge_a{}, edge_b{};
  std::array<float, 3> radiance{1.0f, 1.0f, 1.0f};  // linear, per unit area and solid angle
};

struct TriangleScene {
  std::uint64_t seed = 0;
  std::vector<TriangleMesh> meshes;
  std::vector<SurfaceMaterial> materials;
  std::vector<TextureImage> textures;
  std::vector<AreaLight> lights;
  std::array<float, 3> sky{0.0f, 0.0f, 0.0f};  // radiance of rays that leave the scene
  double ceiling_height = 2.8;
  Camera camera;
};

}  // namespace panonav::scenegen
