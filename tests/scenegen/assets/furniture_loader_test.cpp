// SPDX-License-Identifier: Apache-2.0
// A cube model in a zip made here, loaded and fitted: its box, the side its marked face ends on,
// texture coordinates, materials and texture, all worked out by hand.
#include "assets/furniture_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "fixture_zip.hpp"

namespace panonav::scenegen {
namespace {

using testing::bytes_of;

// A box of 2 x 4 x 6 model units (x, y up, z) from (10, 20, 30), SH3D's y-up frame. The face at
// z = 36 (SH3D's front) has material "front", textured, with texture coordinates on its
// corners; the face at x = 10 is "left"; the rest are "body".
constexpr const char* kCubeObj =
    "mtllib cube.mtl\n"
    "v 10 20 30\nv 12 20 30\nv 12 24 30\nv 10 24 30\n"  // z = 30 (back)
    "v 10 20 36\nv 12 20 36\nv 12 24 36\nv 10 24 36\n"  // z = 36 (front)
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\n"
    "usemtl front\n"
    "f 5/1/1 6/2/1 7/3/1 8/4/1\n"
    "usemtl body\n"
    "f 1 4 3 2\n"
    "f 2 3 7 6\n"
    "f 4 8 7 3\n"
    "f 1 2 6 5\n"
    "usemtl left\n"
    "f -8 -4 -1 -5\n";  // x = 10: vertices 1 5 8 4

constexpr const char* kCubeMtl =
    "newmtl body\nKd 0.5 0.5 0.5\nKs 0.2 0.2 0.2\nNs 50\nillum 2\n"
    "newmtl front\nKd 0.8 0.8 0.8\nd 0.5\nillum 1\nmap_Kd C:\\Users\\someone\\Paint.PNG\n"
    "newmtl left\nKd 1 0 0\n";

// 2 x 2 pixels, rows top to bottom: red green / blue white.
const std::vector<std::uint8_t> kPixels = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};

class CubeModel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    const std::vector<std::uint8_t> png = testing::png_bytes(dir_, 2, 2, kPixels);
    ASSERT_FALSE(png.empty());
    zip_ = (dir_ / "cat.sh3f").string();
    ASSERT_TRUE(testing::write_zip(zip_, {{"models/cube/cube.obj", bytes_of(kCubeObj)},
                                          {"models/cube/cube.mtl", bytes_of(kCubeMtl)},
                                          {"models/cube/paint.png", png}}));
  }

  FurnitureModel load(const FurnitureFit& fit) {
    Result<ZipArchive> z = ZipArchive::open(zip_);
    EXPECT_TRUE(z.is_ok()) << z.status().to_string();
    if (!z.is_ok()) return {};
    Result<FurnitureModel> m = load_furniture_model(*z, "models/cube/cube.obj", fit, "cube");
    EXPECT_TRUE(m.is_ok()) << m.status().to_string();
    return m.is_ok() ? std::move(m).value() : FurnitureModel{};
  }

  testing::fs::path dir_;
  std::string zip_;
};

// The vertices of the triangles whose material is `material`.
std::vector<std::array<float, 3>> vertices_of(const FurnitureModel& m, int material) {
  std::vector<std::array<float, 3>> out;
  const TriangleMesh& p = m.parts.at(0);
  for (std::size_t t = 0; t < p.materials.size(); ++t) {
    if (p.materials[t] != material) continue;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = p.indices[3 * t + k];
      out.push_back({p.positions[3 * v], p.positions[3 * v + 1], p.positions[3 * v + 2]});
    }
  }
  return out;
}

TEST_F(CubeModel, FitsTheCatalogueBoxWithTheFrontFacingMinusY) {
  const FurnitureModel m = load({1.0, 0.5, 2.0, std::nullopt});
  ASSERT_EQ(m.parts.size(), 1u);
  const TriangleMesh& p = m.parts[0];
  EXPECT_EQ(p.name, "cube");
  EXPECT_EQ(p.indices.size(), 12u * 3);  // six quads
  EXPECT_EQ(p.materials.size(), 12u);
  // 8 corners; the 4 of the front face also carry texture coordinates, so they appear twice.
  EXPECT_EQ(p.positions.size(), 12u * 3);
  std::array<float, 3> lo{1e9f, 1e9f, 1e9f}, hi{-1e9f, -1e9f, -1e9f};
  for (std::size_t i = 0; i < p.positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], p.positions[i]);
    hi[i % 3] = std::max(hi[i % 3], p.positions[i]);
  }
  EXPECT_FLOAT_EQ(lo[0], -0.5f);
  EXPECT_FLOAT_EQ(hi[0], 0.5f);
  EXPECT_FLOAT_EQ(lo[1], -0.25f);
  EXPECT_FLOAT_EQ(hi[1], 0.25f);
  EXPECT_FLOAT_EQ(lo[2], 0.0f);
  EXPECT_FLOAT_EQ(hi[2], 2.0f);

  // Materials in first-use order: front, body, left.
  for (const auto& v : vertices_of(m, 0)) EXPECT_FLOAT_EQ(v[1], -0.25f);  // SH3D +z: our -y
  for (const auto& v : vertices_of(m, 2)) EXPECT_FLOAT_EQ(v[0], -0.5f);   // x = 10: our -x
  EXPECT_EQ(vertices_of(m, 0).size(), 6u);
}

TEST_F(CubeModel, TextureCoordinatesFollowTheirCorners) {
  const FurnitureModel m = load({1.0, 0.5, 2.0, std::nullopt});
  const TriangleMesh& p = m.parts.at(0);
  ASSERT_EQ(p.uvs.size(), p.positions.size() / 3 * 2);
  // OBJ vertex 7 (12, 24, 36) with vt 3 (1, 1) is our (0.5, -0.25, 2).
  bool found = false;
  for (std::size_t v = 0; v < p.positions.size() / 3; ++v) {
    if (p.positions[3 * v] == 0.5f && p.positions[3 * v + 1] == -0.25f &&
        p.positions[3 * v + 2] == 2.0f && p.uvs[2 * v] == 1.0f && p.uvs[2 * v + 1] == 1.0f) {
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(CubeModel, MaterialsAndTexture) {
  const FurnitureModel m = load({1.0, 0.5, 2.0, std::nullopt});
  ASSERT_EQ(m.materials.size(), 3u);
  const SurfaceMaterial& front = m.materials[0];
  const SurfaceMaterial& body = m.materials[1];
  const SurfaceMaterial& left = m.materials[2];
  // Kd 0.8 grey beside a texture becomes white; sRGB 0.5 is linear ((0.555 / 1.055) ^ 2.4).
  EXPECT_EQ(front.texture, 0);
  EXPECT_FLOAT_EQ(front.diffuse[0], 1.0f);
  EXPECT_FLOAT_EQ(front.opacity, 0.5f);
  EXPECT_FLOAT_EQ(front.specular, 0.0f);  // illum 1: no highlight
  EXPECT_EQ(body.texture, -1);
  EXPECT_NEAR(body.diffuse[1], 0.214041, 1e-5);
  EXPECT_NEAR(body.specular, 0.2, 1e-6);
  EXPECT_FLOAT_EQ(body.shininess, 50.0f);
  EXPECT_FLOAT_EQ(left.diffuse[0], 1.0f);
  EXPECT_FLOAT_EQ(left.diffuse[1], 0.0f);
  // The Windows path was found by its file name, ignoring case, and the pixels kept as they are.
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_EQ(m.textures[0].width, 2);
  EXPECT_EQ(m.textures[0].height, 2);
  EXPECT_EQ(m.textures[0].rgb, kPixels);
  EXPECT_TRUE(m.warnings.empty());
}

TEST_F(CubeModel, ModelRotationIsAppliedBeforeTheFit) {
  // Rows (0 0 1) (0 1 0) (-1 0 0): p' = (z, y, -x). The model's z (6 units) becomes the width,
  // its -x side (x = 10, material "left") the front, and its z = 36 face the +x side.
  const FurnitureModel m = load({1.0, 0.5, 2.0, std::array<double, 9>{0, 0, 1, 0, 1, 0, -1, 0, 0}});
  for (const auto& v : vertices_of(m, 2)) EXPECT_FLOAT_EQ(v[1], -0.25f);
  for (const auto& v : vertices_of(m, 0)) EXPECT_FLOAT_EQ(v[0], 0.5f);
  float top = 0;
  for (const auto& v : vertices_of(m, 1)) top = std::max(top, v[2]);
  EXPECT_FLOAT_EQ(top, 2.0f);
}

TEST_F(CubeModel, MissingTextureLeavesTheMaterialPlainWithAWarning) {
  const std::string obj = "mtllib cube.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 1\nusemtl t\nf 1 2 3\n";
  const std::string mtl = "newmtl t\nKd 0.2 0.4 0.8\nmap_Kd /Users/x/absent.jpg\n";
  const std::string zip = (dir_ / "b.zip").string();
  ASSERT_TRUE(testing::write_zip(zip, {{"m/a.obj", bytes_of(obj)}, {"m/cube.mtl", bytes_of(mtl)}}));
  Result<ZipArchive> z = ZipArchive::open(zip);
  ASSERT_TRUE(z.is_ok());
  Result<FurnitureModel> m = load_furniture_model(*z, "m/a.obj", {1, 1, 1, std::nullopt}, "a");
  ASSERT_TRUE(m.is_ok()) << m.status().to_string();
  EXPECT_EQ(m->materials.at(0).texture, -1);
  EXPECT_NEAR(m->materials[0].diffuse[2], 0.603827, 1e-5);  // sRGB 0.8 in linear light
  ASSERT_EQ(m->warnings.size(), 1u);
  EXPECT_NE(m->warnings[0].find("absent.jpg"), std::string::npos);
}

TEST_F(CubeModel, MalformedMtlIsAnErrorNamingIt) {
  const std::string zip = (dir_ / "c.zip").string();
  ASSERT_TRUE(testing::write_zip(zip, {{"m/a.obj", bytes_of("mtllib x.mtl\nv 0 0 0\nf 1 1 1\n")},
                                       {"m/x.mtl", bytes_of("newmtl a\nKd 1 1\n")}}));
  Result<ZipArchive> z = ZipArchive::open(zip);
  ASSERT_TRUE(z.is_ok());
  const auto m = load_furniture_model(*z, "m/a.obj", {1, 1, 1, std::nullopt}, "a");
  ASSERT_FALSE(m.is_ok());
  EXPECT_NE(m.status().message().find("m/x.mtl:2"), std::string::npos) << m.status().message();
}

TEST_F(CubeModel, SeveralMaterialLibrariesOnOneLine) {
  const std::string obj =
      "mtllib a.mtl b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 1\n"
      "usemtl one\nf 1 2 3\nusemtl two\nf 1 3 2\n";
  const std::string zip = (dir_ / "d.zip").string();
  ASSERT_TRUE(testing::write_zip(zip, {{"m/x.obj", bytes_of(obj)},
                                       {"m/a.mtl", bytes_of("newmtl one\nKd 1 0 0\n")},
                                       {"m/b.mtl", bytes_of("newmtl two\nKd 0 0 1\n")}}));
  Result<ZipArchive> z = ZipArchive::open(zip);
  ASSERT_TRUE(z.is_ok());
  const auto m = load_furniture_model(*z, "m/x.obj", {1, 1, 1, std::nullopt}, "x");
  ASSERT_TRUE(m.is_ok()) << m.status().to_string();
  ASSERT_EQ(m->materials.size(), 2u);
  EXPECT_FLOAT_EQ(m->materials[0].diffuse[0], 1.0f);
  EXPECT_FLOAT_EQ(m->materials[1].diffuse[2], 1.0f);
  EXPECT_TRUE(m->warnings.empty());
}

TEST(ArchivePaths, JoinAndFind) {
  EXPECT_EQ(join_archive_path("a/b/", "c.jpg").value_or("?"), "a/b/c.jpg");
  EXPECT_EQ(join_archive_path("a/b/", "..\\t\\.\\c.jpg").value_or("?"), "a/t/c.jpg");
  EXPECT_EQ(join_archive_path("", "/x/y.png").value_or("?"), "x/y.png");
  EXPECT_FALSE(join_archive_path("a/", "../../c.jpg").has_value());
}

}  // namespace
}  // namespace panonav::scenegen
