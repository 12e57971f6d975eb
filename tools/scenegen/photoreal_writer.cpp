// SPDX-License-Identifier: Apache-2.0
#include "photoreal_writer.hpp"

#include <cmath>
#include <limits>

#include "codecs/file_bytes.hpp"
#include "codecs/image_file.hpp"
#include "depth_png.hpp"
#include "json_text.hpp"
#include "mesh_sector_truth.hpp"
#include "rng.hpp"
#include "scene_json.hpp"
#include "scene_writer.hpp"

namespace panonav::scenegen {
namespace {

// Distinct streams from one scene seed, so that the room and its look vary independently.
constexpr std::uint64_t kFilmStream = 0x66696c6d5f736565ull;
constexpr std::uint64_t kEffectsStream = 0x6566666563747321ull;
constexpr std::uint64_t kSamplesStream = 0x73616d706c657321ull;

Status write_text_file(const std::string& path, const std::string& text) {
  return codecs::write_file_bytes(
      path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                          text.size()));
}

}  // namespace

RenderOptions photoreal_render_options(std::uint64_t seed, const PhotorealOptions& options) {
  RenderOptions r;
  r.width = options.width;
  r.height = options.height;
  r.threads = options.threads;
  // The sample count is part of the randomisation too: fewer samples leave more grain, as a
  // cheaper camera in dimmer light would.
  r.samples_per_pixel = 4 + static_cast<int>(Rng(seed ^ kSamplesStream).next() % 5);
  r.film = random_film_options(seed ^ kFilmStream);
  r.effects = random_camera_effects(seed ^ kEffectsStream);
  return r;
}

Result<PhotorealFrame> make_photoreal_frame(const EmbreeDevice& device, const AssetLibrary& lib,
                                            std::uint64_t seed, const PhotorealOptions& options) {
  PhotorealFrame f;
  PANONAV_ASSIGN_OR_RETURN(f.scene, furnished_scene(lib, seed));
  PANONAV_ASSIGN_OR_RETURN(
      f.pano, render_photoreal(device, f.scene.scene, photoreal_render_options(seed, options)));
  // The body is the robot's own: no depth to learn there, and its label is already unknown.
  for (std::size_t i = 0; i < f.pano.robot_mask.size(); ++i) {
    if (f.pano.robot_mask[i] != 0) f.pano.depth[i] = std::numeric_limits<float>::infinity();
  }
  return f;
}

std::string photoreal_scene_json(const FurnishedScene& fs, int width, int height,
                                 const SectorTruthOptions& o,
                                 const std::vector<SectorTruth>& sectors) {
  JsonText j;
  const TriangleScene& s = fs.scene;
  const Camera& c = s.camera;
  j << "{\n  \"seed\": " << s.seed << ",\n  \"width\": " << u(width)
    << ",\n  \"height\": " << u(height)
    << ",\n  \"depth_encoding\": {\"units_per_metre\": 512, \"invalid\": 65535},\n";
  j << "  \"camera\": {\"position\": [" << c.position[0] << ", " << c.position[1] << ", "
    << c.position[2] << "], \"height\": " << c.position[2] << ", \"yaw\": " << c.yaw
    << ", \"pitch\": " << c.pitch << ", \"roll\": " << c.roll
    << "},\n  \"robot\": {\"base_radius\": " << fs.robot_radius << "},\n";
  int doors = 0, windows = 0;
  for (const Opening& op : fs.plan.openings) (op.door ? doors : windows) += 1;
  j << "  \"room\": {\"kind\": " << json_quote(room_kind_name(fs.plan.kind)) << ", \"shape\": \""
    << (fs.plan.l_shaped ? "L" : "rectangle") << "\", \"ceiling_height\": " << s.ceiling_height
    << ", \"outline\": [";
  for (std::size_t i = 0; i < fs.plan.outline.size(); ++i) {
    j << (i ? ", [" : "[") << fs.plan.outline[i].x << ", " << fs.plan.outline[i].y << "]";
  }
  j << "], \"doors\": " << u(doors) << ", \"windows\": " << u(windows)
    << ", \"lights\": " << u(s.lights.size()) << ",\n    \"furniture\": [";
  for (std::size_t i = 0; i < fs.furniture.size(); ++i) {
    j << (i ? ", " : "") << json_quote(fs.furniture[i]);
  }
  j << "]},\n";
  append_sectors_json(j, o, sectors);
  j << "}\n";
  return j.take();
}

Status write_photoreal_scene(const EmbreeDevice& device, const AssetLibrary& lib,
                             const std::string& dir, int index, std::uint64_t seed,
                             const PhotorealOptions& options) {
  PANONAV_ASSIGN_OR_RETURN(PhotorealFrame f, make_photoreal_frame(device, lib, seed, options));
  const PhotorealPanorama& p = f.pano;
  const std::string base = dir + "/" + scene_stem(index);
  const auto w = static_cast<std::size_t>(p.width);
  PANONAV_RETURN_IF_ERROR(codecs::write_png_rgb(
      base + "_rgb.png", vision::ImageView{p.rgb.data(), p.width, p.height, w * 3}));
  PANONAV_RETURN_IF_ERROR(write_depth_png16(base + "_depth.png", p.depth, p.width, p.height));
  PANONAV_RETURN_IF_ERROR(codecs::write_png_gray(
      base + "_labels.png", vision::GrayView{p.labels.data(), p.width, p.height, w}));
  const auto sectors = exact_mesh_sectors(f.scene.scene, options.sectors);
  return write_text_file(
      base + ".json", photoreal_scene_json(f.scene, p.width, p.height, options.sectors, sectors));
}

}  // namespace panonav::scenegen
