// SPDX-License-Identifier: Apache-2.0
// Textures for a room's floor, walls and ceiling and for the sky behind its windows: Sweet Home
// 3D's own texture catalogue (in its jar, with each texture's real-world size) and a reviewed
// choice of GIMP's patterns (which carry no size: the table gives one chosen by eye). Textures
// meant for gardens (grass, pebbles, a hedge, paving) are left out.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "assets/zip_archive.hpp"
#include "panonav/status.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

enum class SurfaceKind { kFloor, kWall, kCeiling, kSky, kAny };

struct SurfaceTextureInfo {
  std::string name;    // "Wooden floor", "Parque #1"
  std::string source;  // "jar!entry" or the .pat file
  std::string creator, license;
  double width_m = 0.0, height_m = 0.0;  // one repeat of the image, horizontally and vertically
  bool nominal_size = false;             // true: chosen by eye, the source gives none
  unsigned kinds = 0;                    // bit (1 << SurfaceKind) for each kind it suits
  bool in_jar = false;
  std::string entry;  // the jar entry, or the pattern file's path
};

inline bool suits(const SurfaceTextureInfo& t, SurfaceKind kind) {
  return kind == SurfaceKind::kAny || (t.kinds & (1u << static_cast<unsigned>(kind))) != 0;
}

// The textures of SH3D's DefaultTexturesCatalog.properties in `jar` (nullptr: none) and of the
// reviewed GIMP patterns found under `gimp_patterns` ("": none; a pattern of the table that is
// absent is left out). Errors for an unreadable catalogue.
Result<std::vector<SurfaceTextureInfo>> list_surface_textures(const ZipArchive* jar,
                                                              const std::string& gimp_patterns);

// The image, reduced to at most max_side pixels a side. `jar` must be the archive the list was
// made from.
Result<TextureImage> load_surface_texture_image(const SurfaceTextureInfo& info,
                                                const ZipArchive* jar, int max_side);

}  // namespace panonav::scenegen
