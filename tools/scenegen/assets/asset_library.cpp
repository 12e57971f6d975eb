// SPDX-License-Identifier: Apache-2.0
#include "assets/asset_library.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <list>
#include <mutex>
#include <unordered_map>
#include <utility>

namespace panonav::scenegen {

// Least recently used first out, bounded by the models' bytes().
struct AssetLibrary::Cache {
  std::mutex mutex;
  std::list<std::pair<std::size_t, std::shared_ptr<const FurnitureModel>>> order;  // newest first
  std::unordered_map<std::size_t, decltype(order)::iterator> where;
  std::size_t bytes = 0;
};

namespace {

constexpr const char* kFurnitureFolder = "/usr/share/sweethome3d/furniture";
constexpr const char* kDefaultAssetDir = "/var/cache/panonav/sweethome3d";
constexpr const char* kJarInAssetDir = "/usr/share/sweethome3d/sweethome3d.jar";
constexpr const char* kGimpPatterns = "/usr/share/gimp/2.0/patterns";

std::string stem(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

Status must_exist(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return not_found(std::string(what) + " '" + path +
                     "' not found (install with scripts/install-deps.sh --assets)");
  }
  return Status::ok();
}

}  // namespace

AssetPaths default_asset_paths() {
  AssetPaths p;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(kFurnitureFolder, ec)) {
    if (e.path().extension() == ".sh3f") p.catalogues.push_back(e.path().string());
  }
  std::sort(p.catalogues.begin(), p.catalogues.end());
  const char* dir = std::getenv("PANONAV_ASSET_DIR");
  p.textures_jar =
      std::string(dir != nullptr && *dir != '\0' ? dir : kDefaultAssetDir) + kJarInAssetDir;
  p.gimp_patterns = kGimpPatterns;
  return p;
}

AssetLibrary::AssetLibrary() : cache_(std::make_unique<Cache>()) {}
AssetLibrary::AssetLibrary(AssetLibrary&&) noexcept = default;
AssetLibrary& AssetLibrary::operator=(AssetLibrary&&) noexcept = default;
AssetLibrary::~AssetLibrary() = default;

Result<AssetLibrary> AssetLibrary::open(const AssetPaths& paths, const AssetOptions& options) {
  if (paths.catalogues.empty()) {
    return invalid_argument(
        "no furniture catalogue given (install with scripts/install-deps.sh --assets)");
  }
  if (options.furniture_texture_side < 1 || options.surface_texture_side < 1) {
    return invalid_argument("texture sides must be at least 1 pixel");
  }
  AssetLibrary lib;
  lib.options_ = options;
  for (const std::string& path : paths.catalogues) {
    PANONAV_RETURN_IF_ERROR(must_exist(path, "furniture catalogue"));
    PANONAV_ASSIGN_OR_RETURN(ZipArchive archive, ZipArchive::open(path));
    PANONAV_ASSIGN_OR_RETURN(CatalogueContents contents,
                             read_furniture_catalogue(archive, stem(path), lib.archives_.size()));
    for (FurnitureEntry& e : contents.entries) {
      (e.skip ? lib.skipped_ : lib.furniture_).push_back(std::move(e));
    }
    lib.problems_.insert(lib.problems_.end(), contents.problems.begin(), contents.problems.end());
    lib.archives_.push_back(std::move(archive));
  }
  if (!paths.textures_jar.empty()) {
    PANONAV_RETURN_IF_ERROR(must_exist(paths.textures_jar, "Sweet Home 3D jar"));
    PANONAV_ASSIGN_OR_RETURN(ZipArchive jar, ZipArchive::open(paths.textures_jar));
    lib.jar_ = std::make_unique<ZipArchive>(std::move(jar));
  }
  if (!paths.gimp_patterns.empty()) {
    PANONAV_RETURN_IF_ERROR(must_exist(paths.gimp_patterns, "GIMP patterns folder"));
  }
  PANONAV_ASSIGN_OR_RETURN(lib.surfaces_,
                           list_surface_textures(lib.jar_.get(), paths.gimp_patterns));
  lib.surfaces_of_kind_.resize(static_cast<std::size_t>(SurfaceKind::kAny) + 1);
  for (std::size_t k = 0; k < lib.surfaces_of_kind_.size(); ++k) {
    for (std::size_t i = 0; i < lib.surfaces_.size(); ++i) {
      if (suits(lib.surfaces_[i], static_cast<SurfaceKind>(k))) {
        lib.surfaces_of_kind_[k].push_back(i);
      }
    }
  }
  return lib;
}

Result<std::shared_ptr<const FurnitureModel>> AssetLibrary::load_furniture_shared(
    std::size_t index) const {
  if (index >= furniture_.size()) {
    return invalid_argument("furniture index " + std::to_string(index) + " out of range (" +
                            std::to_string(furniture_.size()) + " entries)");
  }
  {
    const std::lock_guard<std::mutex> lock(cache_->mutex);
    if (const auto it = cache_->where.find(index); it != cache_->where.end()) {
      cache_->order.splice(cache_->order.begin(), cache_->order, it->second);
      return it->second->second;
    }
  }
  // Decoded outside the lock: other models can be served meanwhile.
  const FurnitureEntry& e = furniture_[index];
  const FurnitureFit fit{e.width_m, e.depth_m, e.height_m, e.model_rotation};
  FurnitureLoadOptions load;
  load.max_texture_side = options_.furniture_texture_side;
  PANONAV_ASSIGN_OR_RETURN(
      FurnitureModel model,
      load_furniture_model(archives_[e.archive], e.model_path, fit, e.id, load));
  for (TriangleMesh& part : model.parts) {
    part.label = e.label;
    part.obstacle = e.obstacle;
  }
  auto shared = std::make_shared<const FurnitureModel>(std::move(model));
  const std::size_t bytes = shared->bytes();
  if (bytes <= options_.cache_bytes) {
    const std::lock_guard<std::mutex> lock(cache_->mutex);
    if (cache_->where.count(index) == 0) {
      cache_->order.emplace_front(index, shared);
      cache_->where[index] = cache_->order.begin();
      cache_->bytes += bytes;
      while (cache_->bytes > options_.cache_bytes) {
        cache_->bytes -= cache_->order.back().second->bytes();
        cache_->where.erase(cache_->order.back().first);
        cache_->order.pop_back();
      }
    }
  }
  return std::shared_ptr<const FurnitureModel>(std::move(shared));
}

Result<FurnitureModel> AssetLibrary::load_furniture(std::size_t index) const {
  PANONAV_ASSIGN_OR_RETURN(const std::shared_ptr<const FurnitureModel> model,
                           load_furniture_shared(index));
  return FurnitureModel(*model);
}

std::size_t AssetLibrary::surface_texture_count(SurfaceKind kind) const {
  return surfaces_of_kind_[static_cast<std::size_t>(kind)].size();
}

const SurfaceTextureInfo* AssetLibrary::surface_texture_info(SurfaceKind kind,
                                                             std::size_t index) const {
  const std::vector<std::size_t>& of_kind = surfaces_of_kind_[static_cast<std::size_t>(kind)];
  return index < of_kind.size() ? &surfaces_[of_kind[index]] : nullptr;
}

Result<TextureImage> AssetLibrary::load_surface_texture(SurfaceKind kind, std::size_t index,
                                                        double* size_m) const {
  if (index >= surface_texture_count(kind)) {
    return invalid_argument("surface texture index " + std::to_string(index) + " out of range (" +
                            std::to_string(surface_texture_count(kind)) + " of this kind)");
  }
  const SurfaceTextureInfo& info = *surface_texture_info(kind, index);
  PANONAV_ASSIGN_OR_RETURN(
      TextureImage image,
      load_surface_texture_image(info, jar_.get(), options_.surface_texture_side));
  if (size_m != nullptr) *size_m = info.width_m;
  return image;
}

}  // namespace panonav::scenegen
