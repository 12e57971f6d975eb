// SPDX-License-Identifier: Apache-2.0
// The installed assets (scripts/install-deps.sh --assets: sweethome3d-furniture 1.8,
// sweethome3d's jar, gimp-data): every catalogue entry gets exactly one outcome, the counts per
// class are printed, and a sample of each class loads at its catalogue size. Skipped where the
// packages are not installed.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "assets/asset_library.hpp"
#include "assets/furniture_classes.hpp"

namespace panonav::scenegen {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

class InstalledAssets : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const AssetPaths paths = default_asset_paths();
    if (paths.catalogues.empty() || !std::filesystem::exists(paths.textures_jar)) return;
    const auto start = std::chrono::steady_clock::now();
    Result<AssetLibrary> lib = AssetLibrary::open(paths);
    open_ms_ = ms_since(start);
    ASSERT_TRUE(lib.is_ok()) << lib.status().to_string();
    lib_ = new AssetLibrary(std::move(lib).value());
  }
  static void TearDownTestSuite() {
    delete lib_;
    lib_ = nullptr;
  }
  void SetUp() override {
    // The photoreal build trains on these: a build without them is not a skip but a missing
    // dependency (scripts/test.sh installs them).
    if (lib_ == nullptr) FAIL() << "assets not installed (scripts/install-deps.sh --assets)";
  }

  const FurnitureEntry* find(const std::string& id) const {
    for (const auto* list : {&lib_->furniture(), &lib_->skipped_furniture()}) {
      for (const FurnitureEntry& e : *list) {
        if (e.id == id) return &e;
      }
    }
    return nullptr;
  }

  static AssetLibrary* lib_;
  static double open_ms_;
};

AssetLibrary* InstalledAssets::lib_ = nullptr;
double InstalledAssets::open_ms_ = 0.0;

TEST_F(InstalledAssets, EveryEntryHasExactlyOneOutcome) {
  for (const std::string& p : lib_->problems()) ADD_FAILURE() << p;
  // Entries per catalogue in sweethome3d-furniture 1.8, counted in the properties files.
  std::map<std::string, int> per_catalogue;
  for (const auto* list : {&lib_->furniture(), &lib_->skipped_furniture()}) {
    for (const FurnitureEntry& e : *list) ++per_catalogue[e.catalog];
  }
  EXPECT_EQ(per_catalogue["BlendSwap-CC-0"], 175);
  EXPECT_EQ(per_catalogue["BlendSwap-CC-BY"], 135);
  EXPECT_EQ(per_catalogue["KatorLegaz"], 90);
  EXPECT_EQ(per_catalogue["Reallusion"], 25);
  EXPECT_EQ(per_catalogue["Scopia"], 395);

  std::map<std::string, int> per_outcome;
  std::vector<int> per_rule(furniture_class_rules().size(), 0);
  for (const auto* list : {&lib_->furniture(), &lib_->skipped_furniture()}) {
    for (const FurnitureEntry& e : *list) {
      ASSERT_GE(e.class_rule, 0) << e.id;
      ++per_rule[static_cast<std::size_t>(e.class_rule)];
      ++per_outcome[std::string(outcome_name({e.skip, e.label, e.obstacle, e.class_rule}))];
    }
  }
  std::printf("catalogue entries per outcome (opened in %.0f ms):\n", open_ms_);
  for (const auto& [name, n] : per_outcome) std::printf("  %-9s %4d\n", name.c_str(), n);
  std::printf("entries decided by each row of the class table:\n");
  for (std::size_t i = 0; i < per_rule.size(); ++i) {
    std::printf("  row %2zu %4d  %.*s\n", i, per_rule[i],
                static_cast<int>(furniture_class_rules()[i].why.size()),
                furniture_class_rules()[i].why.data());
  }
  // Every FreDSNet furniture class the catalogues have, and some of each kind of skip.
  for (const char* c : {"board", "bookcase", "chair", "clutter", "column", "door", "floor", "sofa",
                        "table", "window", "skip"}) {
    EXPECT_GT(per_outcome[c], 0) << c;
  }
}

TEST_F(InstalledAssets, HandCheckedEntries) {
  const std::pair<const char*, const char*> cases[] = {
      {"Blend Swap CC-0#armchair", "chair"},
      {"Blend Swap CC-0#bookcase", "bookcase"},
      {"Blend Swap CC-0#couch", "sofa"},
      {"Blend Swap CC-0#oakChair", "chair"},
      {"Blend Swap CC-0#whiteBoard", "board"},
      {"Blend Swap CC-0#bed1", "clutter"},
      {"Scopia#door", "door"},
      {"Scopia#window_2x1_medium_with_large_pane", "window"},
      {"Reallusion#male01", "clutter"},
      {"Scopia#beige_sofa_2seats", "sofa"},
      {"Scopia#chair", "chair"},
      {"Blend Swap CC-0#led_tv", "clutter"},
  };
  for (const auto& [id, want] : cases) {
    const FurnitureEntry* e = find(id);
    ASSERT_NE(e, nullptr) << id;
    EXPECT_EQ(outcome_name({e->skip, e->label, e->obstacle, e->class_rule}), want) << id;
  }
}

TEST_F(InstalledAssets, SampleOfEachClassLoadsAtItsCatalogueSize) {
  std::map<Label, std::vector<std::size_t>> by_label;
  for (std::size_t i = 0; i < lib_->furniture().size(); ++i) {
    by_label[lib_->furniture()[i].label].push_back(i);
  }
  std::vector<std::size_t> sample;
  for (const auto& [label, list] : by_label) {
    // The first, middle and last of the class: different catalogues and authors.
    for (const std::size_t k : {std::size_t{0}, list.size() / 2, list.size() - 1}) {
      if (std::find(sample.begin(), sample.end(), list[k]) == sample.end()) {
        sample.push_back(list[k]);
      }
    }
  }
  // Models with a modelRotation, whose fit depends on applying it the right way round.
  for (std::size_t i = 0; i < lib_->furniture().size(); ++i) {
    const std::string& id = lib_->furniture()[i].id;
    if (id == "Scopia#beige_sofa_2seats" || id == "Scopia#chair" || id == "Scopia#armchair1") {
      sample.push_back(i);
    }
  }
  double total_ms = 0.0;
  std::size_t triangles = 0;
  for (const std::size_t i : sample) {
    const FurnitureEntry& e = lib_->furniture()[i];
    const auto start = std::chrono::steady_clock::now();
    const Result<std::shared_ptr<const FurnitureModel>> r = lib_->load_furniture_shared(i);
    total_ms += ms_since(start);
    ASSERT_TRUE(r.is_ok()) << e.id << ": " << r.status().to_string();
    const FurnitureModel& m = **r;
    ASSERT_EQ(m.parts.size(), 1u);
    const TriangleMesh& p = m.parts[0];
    EXPECT_EQ(p.label, e.label);
    EXPECT_EQ(p.obstacle, e.obstacle);
    triangles += p.indices.size() / 3;
    float lo[3] = {1e9f, 1e9f, 1e9f}, hi[3] = {-1e9f, -1e9f, -1e9f};
    for (std::size_t k = 0; k < p.positions.size(); ++k) {
      lo[k % 3] = std::min(lo[k % 3], p.positions[k]);
      hi[k % 3] = std::max(hi[k % 3], p.positions[k]);
    }
    const double want[3] = {e.width_m, e.depth_m, e.height_m};
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(hi[a] - lo[a], want[a], 0.01 * want[a]) << e.id << " axis " << a;
    }
    EXPECT_NEAR(lo[2], 0.0, 0.005 * e.height_m) << e.id;
    EXPECT_NEAR(lo[0] + hi[0], 0.0, 0.005 * e.width_m) << e.id;
    EXPECT_NEAR(lo[1] + hi[1], 0.0, 0.005 * e.depth_m) << e.id;
    const std::size_t vertices = p.positions.size() / 3;
    for (const std::uint32_t v : p.indices) ASSERT_LT(v, vertices) << e.id;
    for (const std::uint16_t mat : p.materials) ASSERT_LT(mat, m.materials.size()) << e.id;
    EXPECT_TRUE(p.uvs.empty() || p.uvs.size() == 2 * vertices) << e.id;
    for (const SurfaceMaterial& s : m.materials) {
      EXPECT_LT(s.texture, static_cast<int>(m.textures.size())) << e.id;
    }
    for (const TextureImage& t : m.textures) {
      EXPECT_LE(std::max(t.width, t.height), 256) << t.name;
      EXPECT_EQ(t.rgb.size(), static_cast<std::size_t>(t.width) * t.height * 3) << t.name;
    }
  }
  std::printf("%zu sample models, %zu triangles, loaded in %.0f ms (%.1f ms each)\n", sample.size(),
              triangles, total_ms, total_ms / sample.size());
}

TEST_F(InstalledAssets, SurfaceTexturesOfEachKindLoad) {
  for (const SurfaceKind kind :
       {SurfaceKind::kFloor, SurfaceKind::kWall, SurfaceKind::kCeiling, SurfaceKind::kSky}) {
    ASSERT_GT(lib_->surface_texture_count(kind), 0u) << static_cast<int>(kind);
    for (std::size_t i = 0; i < lib_->surface_texture_count(kind); ++i) {
      double size = 0;
      const Result<TextureImage> t = lib_->load_surface_texture(kind, i, &size);
      ASSERT_TRUE(t.is_ok()) << t.status().to_string();
      EXPECT_GT(size, 0.0);
      EXPECT_LE(std::max(t->width, t->height), 512);
      EXPECT_GT(std::min(t->width, t->height), 0);
    }
  }
  std::printf("surface textures: %zu floor, %zu wall, %zu ceiling, %zu sky\n",
              lib_->surface_texture_count(SurfaceKind::kFloor),
              lib_->surface_texture_count(SurfaceKind::kWall),
              lib_->surface_texture_count(SurfaceKind::kCeiling),
              lib_->surface_texture_count(SurfaceKind::kSky));
}

}  // namespace
}  // namespace panonav::scenegen
