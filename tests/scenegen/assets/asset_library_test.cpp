// SPDX-License-Identifier: Apache-2.0
// The library over a catalogue made here: a .sh3f with a properties file (escapes included), a
// cube model and a texture, and a jar with a texture catalogue.
#include "assets/asset_library.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <string>
#include <vector>

#include "fixture_zip.hpp"

namespace panonav::scenegen {
namespace {

using testing::bytes_of;

constexpr const char* kProperties =
    "# test catalogue\n"
    "license=Public domain\n"
    "id#1=Test#cube\n"
    "name#1=Cube\\u00e9 table\n"  // "Cubeé table": a table
    "category#1=Living room\n"
    "tags#1=Test, \\\n"
    "       Cube\n"
    "model#1=/m/cube.obj\n"
    "width#1=100\n"
    "depth#1 = 50\n"
    "height#1:200\n"
    "elevation#1=10\n"
    "dropOnTopElevation#1=75\n"
    "creator#1=Someone\\: me\n"
    "doorOrWindow#1=false\n"
    "\n"
    "id#2=Test#car\n"
    "name#2=Car\n"
    "category#2=Vehicles\n"
    "model#2=/m/cube.obj\n"
    "width#2=400\ndepth#2=180\nheight#2=150\n"
    "\n"
    "id#3=Test#broken\n"
    "name#3=Broken\n"
    "category#3=Living room\n"
    "model#3=/m/absent.obj\n"
    "width#3=1\ndepth#3=1\nheight#3=1\n"
    "\n"
    "id#4=Test#rotated\n"
    "name#4=Rug\n"
    "category#4=Living room\n"
    "model#4=/m/cube.obj\n"
    "width#4=200\ndepth#4=300\nheight#4=1\n"
    "modelRotation#4=1 0 0 0 0 1 0 -1 0\n"
    "license#4=CC-BY\n";

constexpr const char* kCube =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

constexpr const char* kTextureCatalogue =
    "license=GPL\n"
    "id#1=eTeks#floor\nname#1=Floor tiles\ncategory#1=Floor\n"
    "image#1=/tex/floor.png\nwidth#1=40\nheight#1=20\ncreator#1=eTeks\n"
    "id#2=eTeks#grass\nname#2=Grass\ncategory#2=Floor\n"
    "image#2=/tex/grass.jpg\nwidth#2=30\nheight#2=30\n"
    "id#3=eTeks#roughcast\nname#3=Roughcast\ncategory#3=Wall\n"
    "image#3=/tex/roughcast.jpg\nwidth#3=20\nheight#3=20\n";

class FixtureLibrary : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    paths_.catalogues = {(dir_ / "Test-Cat.sh3f").string()};
    ASSERT_TRUE(testing::write_zip(paths_.catalogues[0],
                                   {{"PluginFurnitureCatalog.properties", bytes_of(kProperties)},
                                    {"m/cube.obj", bytes_of(kCube)}}));
    std::vector<std::uint8_t> px(600 * 300 * 3, 128);
    const std::vector<std::uint8_t> png = testing::png_bytes(dir_, 600, 300, px);
    paths_.textures_jar = (dir_ / "sh3d.jar").string();
    ASSERT_TRUE(testing::write_zip(paths_.textures_jar,
                                   {{"com/eteks/sweethome3d/io/DefaultTexturesCatalog.properties",
                                     bytes_of(kTextureCatalogue)},
                                    {"tex/floor.png", png},
                                    {"tex/grass.jpg", png},
                                    {"tex/roughcast.jpg", png}}));
  }

  testing::fs::path dir_;
  AssetPaths paths_;
};

TEST_F(FixtureLibrary, ReadsEntriesClassifiesAndReportsProblems) {
  Result<AssetLibrary> lib = AssetLibrary::open(paths_);
  ASSERT_TRUE(lib.is_ok()) << lib.status().to_string();
  ASSERT_EQ(lib->furniture().size(), 2u);
  const FurnitureEntry& e = lib->furniture()[0];
  EXPECT_EQ(e.id, "Test#cube");
  EXPECT_EQ(e.name, "Cube\xC3\xA9 table");
  EXPECT_EQ(e.catalog, "Test-Cat");
  EXPECT_EQ(e.tags, "Test, Cube");
  EXPECT_EQ(e.creator, "Someone: me");
  EXPECT_EQ(e.license, "Public domain");
  EXPECT_EQ(e.label, kTable);
  EXPECT_DOUBLE_EQ(e.width_m, 1.0);
  EXPECT_DOUBLE_EQ(e.depth_m, 0.5);
  EXPECT_DOUBLE_EQ(e.height_m, 2.0);
  EXPECT_DOUBLE_EQ(e.elevation_m, 0.1);
  EXPECT_DOUBLE_EQ(e.drop_on_top_m, 0.75);
  EXPECT_FALSE(e.door_or_window);
  const FurnitureEntry& rug = lib->furniture()[1];
  EXPECT_EQ(rug.label, kFloor);
  EXPECT_FALSE(rug.obstacle);
  EXPECT_EQ(rug.license, "CC-BY");
  ASSERT_TRUE(rug.model_rotation.has_value());
  EXPECT_DOUBLE_EQ((*rug.model_rotation)[5], 1.0);
  EXPECT_DOUBLE_EQ(rug.drop_on_top_m, 0.01);  // its height when the catalogue says nothing

  ASSERT_EQ(lib->skipped_furniture().size(), 1u);
  EXPECT_EQ(lib->skipped_furniture()[0].name, "Car");
  ASSERT_EQ(lib->problems().size(), 1u);
  EXPECT_NE(lib->problems()[0].find("absent.obj"), std::string::npos);
}

TEST_F(FixtureLibrary, LoadsFittedLabelledModelsAndCachesThem) {
  Result<AssetLibrary> lib = AssetLibrary::open(paths_);
  ASSERT_TRUE(lib.is_ok());
  Result<FurnitureModel> m = lib->load_furniture(0);
  ASSERT_TRUE(m.is_ok()) << m.status().to_string();
  ASSERT_EQ(m->parts.size(), 1u);
  EXPECT_EQ(m->parts[0].label, kTable);
  EXPECT_TRUE(m->parts[0].obstacle);
  EXPECT_EQ(m->parts[0].indices.size(), 36u);
  float hi_z = 0, lo_y = 0;
  for (std::size_t i = 0; i < m->parts[0].positions.size(); i += 3) {
    lo_y = std::min(lo_y, m->parts[0].positions[i + 1]);
    hi_z = std::max(hi_z, m->parts[0].positions[i + 2]);
  }
  EXPECT_FLOAT_EQ(lo_y, -0.25f);
  EXPECT_FLOAT_EQ(hi_z, 2.0f);
  EXPECT_EQ(lib->load_furniture(1).value().parts[0].obstacle, false);

  const auto a = lib->load_furniture_shared(0);
  const auto b = lib->load_furniture_shared(0);
  ASSERT_TRUE(a.is_ok() && b.is_ok());
  EXPECT_EQ(a->get(), b->get());  // the cached model itself

  const auto out = lib->load_furniture(2);
  ASSERT_FALSE(out.is_ok());
  EXPECT_EQ(out.status().code(), StatusCode::kInvalidArgument);
}

TEST_F(FixtureLibrary, CacheBoundIsKept) {
  AssetOptions options;
  options.cache_bytes = 1;  // smaller than any model: nothing is kept
  Result<AssetLibrary> lib = AssetLibrary::open(paths_, options);
  ASSERT_TRUE(lib.is_ok());
  const auto a = lib->load_furniture_shared(0);
  const auto b = lib->load_furniture_shared(0);
  ASSERT_TRUE(a.is_ok() && b.is_ok());
  EXPECT_NE(a->get(), b->get());
}

TEST_F(FixtureLibrary, SurfaceTextures) {
  Result<AssetLibrary> lib = AssetLibrary::open(paths_);
  ASSERT_TRUE(lib.is_ok());
  // Grass is an outdoor texture; roughcast suits walls and ceilings.
  EXPECT_EQ(lib->surface_texture_count(SurfaceKind::kFloor), 1u);
  EXPECT_EQ(lib->surface_texture_count(SurfaceKind::kWall), 1u);
  EXPECT_EQ(lib->surface_texture_count(SurfaceKind::kCeiling), 1u);
  EXPECT_EQ(lib->surface_texture_count(SurfaceKind::kSky), 0u);
  EXPECT_EQ(lib->surface_texture_count(SurfaceKind::kAny), 2u);
  double size = 0;
  Result<TextureImage> t = lib->load_surface_texture(SurfaceKind::kFloor, 0, &size);
  ASSERT_TRUE(t.is_ok()) << t.status().to_string();
  EXPECT_DOUBLE_EQ(size, 0.4);
  EXPECT_EQ(t->width, 512);  // 600 x 300 reduced to the surface bound
  EXPECT_EQ(t->height, 256);
  const SurfaceTextureInfo* info = lib->surface_texture_info(SurfaceKind::kFloor, 0);
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->name, "Floor tiles");
  EXPECT_DOUBLE_EQ(info->height_m, 0.2);
  EXPECT_FALSE(info->nominal_size);
  EXPECT_EQ(lib->surface_texture_info(SurfaceKind::kFloor, 1), nullptr);
  EXPECT_FALSE(lib->load_surface_texture(SurfaceKind::kSky, 0).is_ok());
}

TEST_F(FixtureLibrary, MissingPathsAreNotFound) {
  AssetPaths p = paths_;
  p.gimp_patterns = (dir_ / "no-patterns").string();
  const auto r = AssetLibrary::open(p);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("no-patterns"), std::string::npos);
  EXPECT_EQ(AssetLibrary::open(AssetPaths{}).status().code(), StatusCode::kInvalidArgument);
}

TEST(DefaultAssetPaths, EnvironmentMovesTheJar) {
  const char* old = getenv("PANONAV_ASSET_DIR");
  const std::string saved = old != nullptr ? old : "";
  setenv("PANONAV_ASSET_DIR", "/somewhere", 1);
  EXPECT_EQ(default_asset_paths().textures_jar, "/somewhere/usr/share/sweethome3d/sweethome3d.jar");
  unsetenv("PANONAV_ASSET_DIR");
  EXPECT_EQ(default_asset_paths().textures_jar,
            "/var/cache/panonav/sweethome3d/usr/share/sweethome3d/sweethome3d.jar");
  EXPECT_EQ(default_asset_paths().gimp_patterns, "/usr/share/gimp/2.0/patterns");
  if (old != nullptr) setenv("PANONAV_ASSET_DIR", saved.c_str(), 1);
}

}  // namespace
}  // namespace panonav::scenegen
