// SPDX-License-Identifier: Apache-2.0
// The photoreal generator's assets: furniture from the Sweet Home 3D catalogues installed by
// `scripts/install-deps.sh --assets` (classified into FreDSNet classes by furniture_classes.hpp),
// and surface textures from SH3D's jar and GIMP's patterns. Opening reads the catalogues'
// properties only; a model is decoded when it is asked for, and the last ones asked for are
// kept in a cache of bounded size. docs/ASSETS.md says where everything comes from, under
// which licence, and how models are oriented.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "assets/furniture_catalog.hpp"
#include "assets/furniture_loader.hpp"
#include "assets/furniture_model.hpp"
#include "assets/surface_textures.hpp"
#include "assets/zip_archive.hpp"
#include "panonav/status.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

struct AssetPaths {
  std::vector<std::string> catalogues;  // .sh3f files
  std::string textures_jar;             // sweethome3d.jar; "" for none
  std::string gimp_patterns;            // GIMP's patterns folder; "" for none
};

// The installed locations: every /usr/share/sweethome3d/furniture/*.sh3f (sorted), the jar
// under $PANONAV_ASSET_DIR (default /var/cache/panonav/sweethome3d, where install-deps.sh
// unpacks the sweethome3d package) at usr/share/sweethome3d/sweethome3d.jar, and
// /usr/share/gimp/2.0/patterns. Lists what is there; open() reports what is missing.
AssetPaths default_asset_paths();

struct AssetOptions {
  int furniture_texture_side = 256;  // see texture_resample.hpp
  int surface_texture_side = 512;    // floors and walls fill more of a panorama
  // Loaded models kept for reuse, bounded by their bytes(). On the installed catalogues a model
  // with its textures is 0.22 MB at the median, 0.8 MB at the 90th percentile and 5 MB at most;
  // all 689 usable ones come to 243 MB, so the default keeps every model once loaded.
  std::size_t cache_bytes = std::size_t{256} << 20;
};

class AssetLibrary {
 public:
  // Reads the catalogues' properties and the texture lists (no model is decoded). NotFound for
  // a path that does not exist; InvalidArgument with no catalogue; the catalogue's own errors.
  static Result<AssetLibrary> open(const AssetPaths& paths, const AssetOptions& options = {});

  AssetLibrary(AssetLibrary&&) noexcept;
  AssetLibrary& operator=(AssetLibrary&&) noexcept;
  ~AssetLibrary();

  // The entries a room may use, in catalogue order (catalogues in the order given).
  const std::vector<FurnitureEntry>& furniture() const { return furniture_; }
  // The entries the class table skips (stairs, cars, trees ...), for review and counts.
  const std::vector<FurnitureEntry>& skipped_furniture() const { return skipped_; }
  // Entries left out for an error, one line each (none on the installed catalogues).
  const std::vector<std::string>& problems() const { return problems_; }

  // Decodes furniture()[index]: OBJ, MTL and textures (reduced to
  // AssetOptions::furniture_texture_side), fitted to the entry's size in the frame of
  // FurnitureModel, its parts labelled from the entry. InvalidArgument for an index out of range;
  // the model's own errors (file and line). Thread-safe.
  Result<FurnitureModel> load_furniture(std::size_t index) const;
  // The same without a copy: the cached model itself.
  Result<std::shared_ptr<const FurnitureModel>> load_furniture_shared(std::size_t index) const;

  std::size_t surface_texture_count(SurfaceKind kind) const;
  // nullptr when index >= surface_texture_count(kind).
  const SurfaceTextureInfo* surface_texture_info(SurfaceKind kind, std::size_t index) const;
  // size_m: the width of one repeat in metres (the height is in surface_texture_info; the
  // catalogue gives it in centimetres; for GIMP patterns it is a nominal size).
  Result<TextureImage> load_surface_texture(SurfaceKind kind, std::size_t index,
                                            double* size_m = nullptr) const;

 private:
  struct Cache;
  AssetLibrary();

  AssetOptions options_;
  std::vector<ZipArchive> archives_;
  std::unique_ptr<ZipArchive> jar_;
  std::vector<FurnitureEntry> furniture_, skipped_;
  std::vector<std::string> problems_;
  std::vector<SurfaceTextureInfo> surfaces_;
  std::vector<std::vector<std::size_t>> surfaces_of_kind_;  // per SurfaceKind, into surfaces_
  std::unique_ptr<Cache> cache_;
};

}  // namespace panonav::scenegen
