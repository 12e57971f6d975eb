// SPDX-License-Identifier: Apache-2.0
// One photoreal scene to disk, in the layout of scene_writer.hpp (docs/SCENEGEN.md): a furnished
// room from the seed, drawn by Embree with randomised light, film and camera effects, exact depth
// and labels (the robot's body invalid and unknown), exact sectors from the triangles.
#pragma once

#include <cstdint>
#include <string>

#include "assets/asset_library.hpp"
#include "furnished_scene.hpp"
#include "render/photoreal_renderer.hpp"
#include "sector_truth.hpp"

namespace panonav::scenegen {

struct PhotorealOptions {
  int width = 256;
  int height = 128;
  int threads = 2;
  SectorTruthOptions sectors;
};

// The render options of scene `seed`: quality from the defaults, film and camera effects drawn
// from the seed (domain randomisation).
RenderOptions photoreal_render_options(std::uint64_t seed, const PhotorealOptions& options);

struct PhotorealFrame {
  FurnishedScene scene;
  PhotorealPanorama pano;
};

// Generates and renders the scene of `seed` (no files).
Result<PhotorealFrame> make_photoreal_frame(const EmbreeDevice& device, const AssetLibrary& lib,
                                            std::uint64_t seed, const PhotorealOptions& options);

// The scene's JSON: the fields of scene_json.hpp (the room's kind and furniture added).
std::string photoreal_scene_json(const FurnishedScene& scene, int width, int height,
                                 const SectorTruthOptions& options,
                                 const std::vector<SectorTruth>& sectors);

// make_photoreal_frame, then DIR/NNNNNN_{rgb,depth,labels}.png and NNNNNN.json.
Status write_photoreal_scene(const EmbreeDevice& device, const AssetLibrary& lib,
                             const std::string& dir, int index, std::uint64_t seed,
                             const PhotorealOptions& options);

}  // namespace panonav::scenegen
