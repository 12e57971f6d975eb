// SPDX-License-Identifier: Apache-2.0
#include "scene_writer.hpp"

#include <cstdio>

#include "codecs/image_file.hpp"
#include "depth_png.hpp"
#include "scene_generator.hpp"
#include "scene_json.hpp"

namespace panonav::scenegen {
namespace {

Status write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return io_error("cannot write " + path);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return io_error("cannot write " + path);
  }
  return Status::ok();
}

}  // namespace

std::string scene_stem(int index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", index);
  return buf;
}

Status write_scene_files(const std::string& dir, int index, const Scene& scene,
                         const Panorama& pano, const SectorTruthOptions& options) {
  const std::string base = dir + "/" + scene_stem(index);
  const auto w = static_cast<std::size_t>(pano.width);
  const vision::ImageView rgb{pano.rgb.data(), pano.width, pano.height, w * 3};
  PANONAV_RETURN_IF_ERROR(codecs::write_png_rgb(base + "_rgb.png", rgb));
  PANONAV_RETURN_IF_ERROR(
      write_depth_png16(base + "_depth.png", pano.depth, pano.width, pano.height));
  const vision::GrayView labels{pano.labels.data(), pano.width, pano.height, w};
  PANONAV_RETURN_IF_ERROR(codecs::write_png_gray(base + "_labels.png", labels));
  const auto sectors = exact_sectors(scene, options);
  return write_text(base + ".json", scene_json(scene, pano.width, pano.height, options, sectors));
}

Status make_scene(const std::string& dir, int index, std::uint64_t seed, int width, int height,
                  const SectorTruthOptions& options) {
  const Scene scene = generate_scene(seed);
  const Panorama pano = render(scene, width, height);
  return write_scene_files(dir, index, scene, pano, options);
}

}  // namespace panonav::scenegen
