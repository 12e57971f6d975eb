// SPDX-License-Identifier: Apache-2.0
// The entries of one Sweet Home 3D furniture catalogue (.sh3f: a zip holding
// PluginFurnitureCatalog.properties, OBJ models and their textures), classified by
// furniture_classes.hpp. Only the properties are read here: loading a model is
// furniture_loader.hpp's job.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "assets/zip_archive.hpp"
#include "panonav/status.hpp"
#include "scene.hpp"

namespace panonav::scenegen {

struct FurnitureEntry {
  std::string id, name, category, catalog;  // catalog: the .sh3f file's stem
  Label label = kClutter;
  double width_m = 0, depth_m = 0, height_m = 0, elevation_m = 0;
  bool door_or_window = false;
  std::string creator, license;

  std::string tags;      // as in the catalogue, comma-separated
  bool obstacle = true;  // false for what the robot drives over (rugs): see furniture_classes
  bool skip = false;     // the class table leaves it out of rooms
  int class_rule = -1;   // the furniture_class_rules() row that decided
  // Where things dropped on it rest, above its base (SH3D's dropOnTopElevation: a seat, a
  // mattress, a shelf); its height when the catalogue says nothing; negative when nothing
  // should be put on it.
  double drop_on_top_m = -1;
  std::size_t archive = 0;  // which catalogue, in the order the library was given them
  std::string model_path;   // the OBJ's entry in the archive
  std::optional<std::array<double, 9>> model_rotation;  // row-major
};

struct CatalogueContents {
  std::vector<FurnitureEntry> entries;  // in the catalogue's order, skipped ones included
  // Entries left out, one line each: a missing or unreadable size, a model the archive lacks,
  // a category the class table has no row for.
  std::vector<std::string> problems;
};

// Reads `archive`'s PluginFurnitureCatalog.properties. `catalog` names the catalogue in the
// entries; `archive_index` is stored in them. Errors only for an unreadable or malformed
// properties file; a bad entry is a problem line and the others are kept.
Result<CatalogueContents> read_furniture_catalogue(const ZipArchive& archive,
                                                   const std::string& catalog,
                                                   std::size_t archive_index);

}  // namespace panonav::scenegen
