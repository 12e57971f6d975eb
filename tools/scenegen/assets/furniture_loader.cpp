// SPDX-License-Identifier: Apache-2.0
#include "assets/furniture_loader.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <string_view>
#include <vector>

#include "assets/obj_model.hpp"
#include "assets/text_numbers.hpp"
#include "assets/texture_resample.hpp"
#include "codecs/image_file.hpp"

namespace panonav::scenegen {
namespace {

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string_view as_text(const std::vector<std::uint8_t>& bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

// Reads and decodes one texture, reduced to the options' size.
Result<TextureImage> load_texture(const ZipArchive& archive, const std::string& entry,
                                  const FurnitureLoadOptions& options) {
  PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes,
                           archive.read(entry, options.max_texture_bytes));
  const std::string name = archive.path() + "!" + entry;
  codecs::ImageLimits limits;
  limits.max_pixels = std::uint64_t{8192} * 8192;
  PANONAV_ASSIGN_OR_RETURN(const vision::RgbImage image, codecs::decode_image(bytes, name, limits));
  const std::size_t size = static_cast<std::size_t>(image.width()) * image.height() * 3;
  return downscale_texture(name, image.width(), image.height(), {image.data(), size},
                           options.max_texture_side);
}

}  // namespace

std::optional<std::string> join_archive_path(const std::string& folder, const std::string& ref) {
  std::string path = folder + ref;
  for (char& c : path) {
    if (c == '\\') c = '/';
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    const std::string part = path.substr(start, end - start);
    if (part == "..") {
      if (parts.empty()) return std::nullopt;
      parts.pop_back();
    } else if (!part.empty() && part != ".") {
      parts.push_back(part);
    }
    start = end + 1;
  }
  std::string joined;
  for (const std::string& p : parts) joined += (joined.empty() ? "" : "/") + p;
  return joined;
}

std::optional<std::string> find_referenced_entry(const ZipArchive& archive,
                                                 const std::string& folder,
                                                 const std::string& ref) {
  std::string base = ref;
  for (char& c : base) {
    if (c == '\\') c = '/';
  }
  base = base.substr(base.rfind('/') + 1);  // npos + 1 == 0: the whole name
  for (const std::string& candidate : {ref, base}) {
    const std::optional<std::string> path = join_archive_path(folder, candidate);
    if (!path || path->empty()) continue;
    if (archive.contains(*path)) return path;
    if (std::optional<std::string> other = archive.find_ignoring_case(*path)) return other;
  }
  return std::nullopt;
}

Result<FurnitureModel> load_furniture_model(const ZipArchive& archive, const std::string& obj_entry,
                                            const FurnitureFit& fit, const std::string& name,
                                            const FurnitureLoadOptions& options) {
  const std::string where = archive.path() + "!" + obj_entry;
  PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> obj_bytes,
                           archive.read(obj_entry, options.max_obj_bytes));
  PANONAV_ASSIGN_OR_RETURN(const ObjModel obj, parse_obj(as_text(obj_bytes), where));

  FurnitureModel model;
  const std::string obj_folder = folder_of(obj_entry);
  std::vector<MtlMaterial> mtl;
  std::vector<std::string> mtl_folders;  // per material, where its map_Kd is relative to
  // "mtllib a.mtl b.mtl" names two files, "mtllib my chair.mtl" one with a blank: the whole
  // line is tried first, then its words.
  std::vector<std::string> libs;
  for (const std::string& lib : obj.mtllibs) {
    if (find_referenced_entry(archive, obj_folder, lib)) {
      libs.push_back(lib);
    } else {
      for (const std::string_view word : split_words(lib)) libs.emplace_back(word);
    }
  }
  for (const std::string& lib : libs) {
    std::optional<std::string> entry = find_referenced_entry(archive, obj_folder, lib);
    if (!entry) {
      model.warnings.push_back(where + ": material library '" + lib + "' not found");
      continue;
    }
    PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes,
                             archive.read(*entry, options.max_mtl_bytes));
    PANONAV_ASSIGN_OR_RETURN(std::vector<MtlMaterial> parsed,
                             parse_mtl(as_text(bytes), archive.path() + "!" + *entry));
    for (MtlMaterial& m : parsed) {
      mtl.push_back(std::move(m));
      mtl_folders.push_back(folder_of(*entry));
    }
  }

  if (obj.material_names.size() > std::numeric_limits<std::uint16_t>::max()) {
    return invalid_argument(where + ": more than 65535 materials");
  }
  std::map<std::string, int> texture_of_entry;
  std::vector<std::uint16_t> material_of;
  for (const std::string& mat_name : obj.material_names) {
    const MtlMaterial* found = nullptr;
    std::size_t found_at = 0;
    for (std::size_t i = mtl.size(); i-- > 0;) {
      if (mtl[i].name == mat_name) {
        found = &mtl[i];
        found_at = i;
        break;
      }
    }
    MtlMaterial fallback;
    if (found == nullptr && !mat_name.empty()) {
      model.warnings.push_back(where + ": material '" + mat_name + "' not defined");
    }
    const MtlMaterial& m = found != nullptr ? *found : fallback;
    int texture = -1;
    if (!m.diffuse_map.empty()) {
      const std::optional<std::string> entry =
          find_referenced_entry(archive, mtl_folders[found_at], m.diffuse_map);
      if (!entry) {
        model.warnings.push_back(where + ": texture '" + m.diffuse_map + "' not found");
      } else if (const auto it = texture_of_entry.find(*entry); it != texture_of_entry.end()) {
        texture = it->second;
      } else {
        Result<TextureImage> image = load_texture(archive, *entry, options);
        if (image.is_ok()) {
          texture = static_cast<int>(model.textures.size());
          model.textures.push_back(std::move(image).value());
        } else {
          model.warnings.push_back(image.status().message());
        }
        texture_of_entry[*entry] = texture;
      }
    }
    material_of.push_back(static_cast<std::uint16_t>(model.materials.size()));
    model.materials.push_back(to_surface_material(m, texture));
  }

  // Materials sharing a missing texture would say so once each.
  std::vector<std::string> unique;
  for (std::string& w : model.warnings) {
    if (std::find(unique.begin(), unique.end(), w) == unique.end()) unique.push_back(std::move(w));
  }
  model.warnings = std::move(unique);

  Result<TriangleMesh> mesh = fit_furniture_mesh(obj, fit, material_of);
  if (!mesh.is_ok()) return invalid_argument(where + ": " + mesh.status().message());
  model.parts.push_back(std::move(mesh).value());
  model.parts.back().name = name;
  return model;
}

}  // namespace panonav::scenegen
