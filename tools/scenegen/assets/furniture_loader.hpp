// SPDX-License-Identifier: Apache-2.0
// One furniture model read from a catalogue archive: the OBJ, the MTL files it names (relative
// to the OBJ's folder) and the textures those name (relative to the MTL's folder), fitted by
// furniture_model.hpp. Textures are found the way SH3D finds them in a catalogue: the path as
// written, then the file name alone in the MTL's folder (exporters wrote their authors'
// absolute paths, "C:/Documents and Settings/.../wood.jpg"), each also ignoring case. A texture
// or MTL file that is missing or cannot be decoded leaves its materials untextured (a warning
// says so): a model is still worth placing with plain colours. A malformed OBJ or MTL is an
// error.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "assets/furniture_model.hpp"
#include "assets/zip_archive.hpp"
#include "panonav/status.hpp"

namespace panonav::scenegen {

struct FurnitureLoadOptions {
  int max_texture_side = 256;  // textures are box-filtered down to this (texture_resample.hpp)
  // The largest files read: above the largest installed model (a 8.8 MB tree) and texture.
  std::uint64_t max_obj_bytes = std::uint64_t{64} << 20;
  std::uint64_t max_mtl_bytes = std::uint64_t{4} << 20;
  std::uint64_t max_texture_bytes = std::uint64_t{32} << 20;
};

// The model at `obj_entry` in `archive`, fitted to `fit`, as one part named `name`.
Result<FurnitureModel> load_furniture_model(const ZipArchive& archive, const std::string& obj_entry,
                                            const FurnitureFit& fit, const std::string& name,
                                            const FurnitureLoadOptions& options = {});

// `ref` (as written in an OBJ or MTL) relative to the archive folder `folder` ("" or ending in
// '/'): backslashes read as '/', "." and ".." resolved; nullopt if ".." climbs out of the root.
std::optional<std::string> join_archive_path(const std::string& folder, const std::string& ref);

// The entry `ref` refers to from `folder`, by the rules above; nullopt if none.
std::optional<std::string> find_referenced_entry(const ZipArchive& archive,
                                                 const std::string& folder, const std::string& ref);

}  // namespace panonav::scenegen
