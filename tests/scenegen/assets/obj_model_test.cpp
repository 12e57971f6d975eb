// SPDX-License-Identifier: Apache-2.0
// The OBJ and MTL parsers: every statement form the catalogues use, counted by hand, and every
// kind of malformed line rejected with its file and line.
#include "assets/obj_model.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "assets/furniture_model.hpp"

namespace panonav::scenegen {
namespace {

ObjModel obj(const std::string& text) {
  Result<ObjModel> r = parse_obj(text, "m.obj");
  EXPECT_TRUE(r.is_ok()) << r.status().to_string();
  return r.is_ok() ? r.value() : ObjModel{};
}

TEST(ObjParser, FanTriangulatesPolygonsOfAnySize) {
  const ObjModel m =
      obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\n"
          "f 1 2 3\n"
          "f 1 2 3 4\n"
          "f 1 2 3 4 5\n");
  EXPECT_EQ(m.positions.size(), 15u);
  ASSERT_EQ(m.triangle_count(), 1u + 2u + 3u);
  // The pentagon's fan: (1 2 3) (1 3 4) (1 4 5), 0-based.
  const std::vector<std::uint32_t> last(m.corner_positions.end() - 9, m.corner_positions.end());
  EXPECT_EQ(last, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
  EXPECT_EQ(m.material_names, std::vector<std::string>{""});
}

TEST(ObjParser, CornerFormsAndRelativeIndices) {
  const ObjModel m =
      obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n"
          "vt 0 0\nvt 1 0\nvt 0 1 0\n"
          "vn 0 0 1\n"
          "f 1/1 2/2 3/3\n"
          "f 1//1 2//1 3//1\n"
          "f -3/-3/-1 -2/-2/-1 -1/-1/-1\n"
          "v 5 5 5\n"
          "f -1 -2 -3\n");
  ASSERT_EQ(m.triangle_count(), 4u);
  EXPECT_EQ(m.corner_uvs[0], 0);
  EXPECT_EQ(m.corner_uvs[2], 2);
  EXPECT_EQ(m.corner_uvs[3], -1);  // v//vn: no texture coordinate
  EXPECT_EQ(m.corner_positions[6], 0u);
  EXPECT_EQ(m.corner_uvs[8], 2);
  // After the fourth v, -1 is that vertex (index 3).
  EXPECT_EQ(m.corner_positions[9], 3u);
  EXPECT_EQ(m.corner_positions[11], 1u);
  EXPECT_FLOAT_EQ(m.uvs[5], 1.0f);
}

TEST(ObjParser, MaterialsLibrariesLinesAndIgnoredStatements) {
  const ObjModel m =
      obj("# exported\n"
          "mtllib my materials.mtl\n"
          "o thing\ng part1 part2\ns off\n"
          "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\n"
          "f 1 2 3\n"
          "usemtl Red Paint\n"
          "f 1 2 3 # trailing comment\n"
          "usemtl wood\n"
          "f 3 2 1\n"
          "usemtl Red Paint\n"
          "f 1 3 2\n"
          "l 1 4\n"
          "f 2 4\n");
  EXPECT_EQ(m.mtllibs, std::vector<std::string>{"my materials.mtl"});
  EXPECT_EQ(m.material_names, (std::vector<std::string>{"", "Red Paint", "wood"}));
  EXPECT_EQ(m.triangle_materials, (std::vector<std::uint32_t>{0, 1, 2, 1}));
  // `l 1 4` and the two-vertex face both count for the bounds only.
  EXPECT_EQ(m.line_positions, (std::vector<std::uint32_t>{0, 3, 1, 3}));
}

TEST(ObjParser, NumberForms) {
  const ObjModel m = obj("v +1.5 -2e-1 3E2 1.0\nv 1 2 3 0.5 0.25 0.125\nvt 0.5\n");
  ASSERT_EQ(m.positions.size(), 6u);
  EXPECT_FLOAT_EQ(m.positions[0], 1.5f);
  EXPECT_FLOAT_EQ(m.positions[1], -0.2f);
  EXPECT_FLOAT_EQ(m.positions[2], 300.0f);
  EXPECT_FLOAT_EQ(m.uvs[0], 0.5f);
  EXPECT_FLOAT_EQ(m.uvs[1], 0.0f);
}

struct BadCase {
  const char* text;
  int line;
  const char* what;
};

TEST(ObjParser, MalformedLinesNameFileAndLine) {
  const BadCase cases[] = {
      {"v 0 0 0\nv 1 0\n", 2, "bad vertex"},
      {"v 0 0 x\n", 1, "bad vertex"},
      {"v 0 0 nan\n", 1, "bad vertex"},
      {"v 0 0 1e999\n", 1, "bad vertex"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, "out-of-range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4, "out-of-range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", 4, "out-of-range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", 4, "out-of-range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1/1 2/1/1 3/1/1\n", 5, "out-of-range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2/ 3/\n", 4, "vertex reference"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n", 4, "vertex reference"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", 4, "vertex reference"},
      {"v 0 0 0\nf 1\n", 2, "fewer than 2"},
      {"v 0 0 0\nl 1\n", 2, "fewer than 2"},
      {"v 0 0 0\nusemtl\n", 2, "usemtl without"},
      {"mtllib   \n", 1, "mtllib without"},
      {"\n\nxyz 1 2 3\n", 3, "unknown statement"},
      {"v 0 0 0\x01\n", 1, "bad vertex"},
  };
  for (const BadCase& c : cases) {
    const Result<ObjModel> r = parse_obj(c.text, "folder/model.obj");
    ASSERT_FALSE(r.is_ok()) << c.text;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    const std::string want = "folder/model.obj:" + std::to_string(c.line) + ": ";
    EXPECT_NE(r.status().message().find(want), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(c.what), std::string::npos) << r.status().message();
  }
}

TEST(ObjParser, ForwardReferencesAreRejected) {
  // Indices refer to vertices already read: checking them there is what keeps every later
  // index in bounds.
  const Result<ObjModel> r = parse_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "m.obj");
  EXPECT_FALSE(r.is_ok());
}

TEST(MtlParser, MaterialsAndTheirStatements) {
  const Result<std::vector<MtlMaterial>> r = parse_mtl(
      "# Blender MTL\n"
      "Ns 20\n"  // before any newmtl: checked and dropped
      "newmtl Red Paint\n"
      "Ka 0.1 0.1 0.1\nKd 0.8 0.1 0.05\nKs 0.5 0.5 0.5\nKe 0 0 0\nNs 96.078431\n"
      "Ni 1.45\nd 0.25\nillum 2\n"
      "map_Kd -s 2 2 1 -o 0.5 -bm 0.3 -clamp on textures\\Wood Grain.JPG\n"
      "map_Bump -bm 0.03 bump.jpg\n"
      "newmtl glass\nKd 0.5\nTr 0.9\nillum 1\n",
      "m.mtl");
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  ASSERT_EQ(r->size(), 2u);
  const MtlMaterial& red = (*r)[0];
  EXPECT_EQ(red.name, "Red Paint");
  EXPECT_FLOAT_EQ(red.diffuse[1], 0.1f);
  EXPECT_FLOAT_EQ(red.specular[2], 0.5f);
  EXPECT_FLOAT_EQ(red.shininess, 96.078431f);
  EXPECT_FLOAT_EQ(red.opacity, 0.25f);
  EXPECT_EQ(red.illum, 2);
  EXPECT_EQ(red.diffuse_map, "textures\\Wood Grain.JPG");
  const MtlMaterial& glass = (*r)[1];
  EXPECT_FLOAT_EQ(glass.diffuse[2], 0.5f);
  EXPECT_NEAR(glass.opacity, 0.1f, 1e-6);
  EXPECT_EQ(glass.diffuse_map, "");
  EXPECT_EQ(find_material(*r, "glass"), &(*r)[1]);
  EXPECT_EQ(find_material(*r, "none"), nullptr);
}

TEST(MtlParser, LaterDefinitionWins) {
  const auto r = parse_mtl("newmtl a\nKd 1 0 0\nnewmtl a\nKd 0 1 0\n", "m.mtl");
  ASSERT_TRUE(r.is_ok());
  EXPECT_FLOAT_EQ(find_material(*r, "a")->diffuse[1], 1.0f);
}

TEST(MtlParser, MalformedLinesNameFileAndLine) {
  const BadCase cases[] = {
      {"newmtl a\nKd 1 0\n", 2, "bad colour"},
      {"newmtl a\nKd 1 0 -1\n", 2, "bad colour"},
      {"newmtl a\nKd spectral file.rfl\n", 2, "bad colour"},
      {"newmtl a\nd 1.5\n", 2, "bad opacity"},
      {"newmtl a\nTr x\n", 2, "bad opacity"},
      {"newmtl a\nNs -1\n", 2, "bad Ns"},
      {"newmtl a\nillum 99\n", 2, "bad illum"},
      {"newmtl a\nmap_Kd\n", 2, "bad map_Kd"},
      {"newmtl a\nmap_Kd -s 1 1 1\n", 2, "bad map_Kd"},
      {"newmtl a\nmap_Kd -unknown 1 a.jpg\n", 2, "bad map_Kd"},
      {"newmtl\n", 1, "newmtl without"},
      {"newmtl a\n\nfoo 1\n", 3, "unknown statement"},
  };
  for (const BadCase& c : cases) {
    const auto r = parse_mtl(c.text, "lib/m.mtl");
    ASSERT_FALSE(r.is_ok()) << c.text;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("lib/m.mtl:" + std::to_string(c.line) + ": "),
              std::string::npos)
        << r.status().message();
    EXPECT_NE(r.status().message().find(c.what), std::string::npos) << r.status().message();
  }
}

TEST(ObjParser, DamagedInputIsRejectedOrUsableNeverACrash) {
  // Random byte changes to a valid model: each result is an error or a model whose indices all
  // fit (fit_furniture_mesh checks them again and must accept it).
  const std::string good =
      "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1\nvt 0 0\nvt 1 1\nvn 0 0 1\n"
      "usemtl m\nf 1/1/1 2/2/1 3/1/1 4/2/1\nf -1 -2 -3\nl 1 2\nf 2//1 3//1\n";
  const char alphabet[] = "0123456789-/ .\nfvtlne#+";
  std::uint64_t state = 12345;
  auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>(state >> 33);
  };
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string text = good;
    for (int k = 0, n = 1 + static_cast<int>(next() % 4); k < n; ++k) {
      text[next() % text.size()] = alphabet[next() % (sizeof(alphabet) - 1)];
    }
    const Result<ObjModel> m = parse_obj(text, "fuzz.obj");
    if (!m.is_ok()) continue;
    ++accepted;
    if (m->triangle_count() == 0) continue;
    const std::vector<std::uint16_t> materials(m->material_names.size(), 0);
    EXPECT_TRUE(fit_furniture_mesh(*m, {1, 1, 1, std::nullopt}, materials).is_ok()) << text;
  }
  EXPECT_GT(accepted, 0);
}

}  // namespace
}  // namespace panonav::scenegen
