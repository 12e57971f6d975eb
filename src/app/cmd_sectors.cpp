// SPDX-License-Identifier: Apache-2.0
// `panonav sectors DEPTH.npy LABELS.png [--config FILE] [--json] [--plot FILE.png]`: the
// free-space scan of one depth map (H x W float32 metres) and its label image (grey PNG of class
// ids, same size), as a table or as JSON {"sectors": [{"angle_deg", "range_m", "state", ...}, ...],
// "diagnostics": {...}} (sectors_report.hpp) where an unknown sector's range_m is null; --plot
// also draws it seen from above.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/sectors_report.hpp"
#include "app/self_mask_file.hpp"
#include "base/file_io.hpp"
#include "codecs/image_file.hpp"
#include "codecs/npy_file.hpp"
#include "nav/free_space.hpp"
#include "nav/free_space_config.hpp"
#include "nav/polar_plot.hpp"

namespace panonav::app {
namespace {

struct Inputs {
  int width = 0, height = 0;
  std::vector<float> depth;
  std::vector<std::uint8_t> labels;
};

Result<Inputs> load(const std::string& depth_path, const std::string& labels_path) {
  PANONAV_ASSIGN_OR_RETURN(codecs::NpyArray depth, codecs::read_npy(depth_path));
  if (depth.dtype != codecs::NpyDtype::kFloat32 || depth.shape.size() != 2) {
    return invalid_argument(depth_path + ": expected a 2-D float32 depth map (H x W)");
  }
  PANONAV_ASSIGN_OR_RETURN(vision::RgbImage image, codecs::read_image_file(labels_path));
  Inputs in;
  in.height = static_cast<int>(depth.shape[0]);
  in.width = static_cast<int>(depth.shape[1]);
  if (image.width() != in.width || image.height() != in.height) {
    return invalid_argument(labels_path + ": label image is " + std::to_string(image.width()) +
                            "x" + std::to_string(image.height()) + " but " + depth_path + " is " +
                            std::to_string(in.width) + "x" + std::to_string(in.height));
  }
  in.depth = std::move(depth.f32);
  in.labels.resize(in.depth.size());
  for (int y = 0; y < in.height; ++y) {
    const std::uint8_t* row = image.view().row(y);
    for (int x = 0; x < in.width; ++x) {
      const std::uint8_t* px = row + 3 * x;
      // A colour image here is most likely the semantic visualisation, not the class ids.
      if (px[0] != px[1] || px[1] != px[2]) {
        return invalid_argument(labels_path + ": not a grey class-id image (pixel " +
                                std::to_string(x) + "," + std::to_string(y) + " has colour)");
      }
      // Models have at most 255 classes (docs/MODEL_FORMAT.md), so 255 is no class id: it is
      // what datasets use for "unlabelled", and reading it as a class would invent obstacles.
      if (px[0] == 255) {
        return invalid_argument(labels_path + ": pixel " + std::to_string(x) + "," +
                                std::to_string(y) +
                                " has label 255, which is no class id (ids are 0..254)");
      }
      in.labels[static_cast<std::size_t>(y) * in.width + x] = px[0];
    }
  }
  return in;
}

}  // namespace

int cmd_sectors(const Args& args) {
  // The plot may not land on an input (or through a symlink): checked before any work.
  if (args.has("plot")) {
    std::vector<std::string> inputs = {args.positional()[0], args.positional()[1]};
    if (args.has("config")) inputs.push_back(args.get("config"));
    if (Status s = check_output_path(args.get("plot"), inputs); !s) {
      return fail(Status(s.code(), "--plot " + s.message()));
    }
  }
  nav::FreeSpaceOptions options;
  if (args.has("config")) {
    auto parsed = nav::read_free_space_config(args.get("config"));
    if (!parsed) return fail(parsed.status());
    options = *parsed;
  }
  auto in = load(args.positional()[0], args.positional()[1]);
  if (!in) return fail(in.status());
  std::vector<std::uint8_t> mask;
  if (Status s = attach_self_mask(options, in->width, in->height, &mask); !s) return fail(s);
  auto fs = nav::FreeSpace::create(options, in->width, in->height);
  if (!fs) return fail(fs.status());
  const auto w = static_cast<std::size_t>(in->width);
  SectorScan scan;
  const Status s = fs->compute({in->depth.data(), in->width, in->height, w},
                               {in->labels.data(), in->width, in->height, w}, scan);
  if (!s.is_ok()) return fail(s);
  if (args.has("plot")) {
    constexpr int kPlotSize = 512;
    auto image = vision::RgbImage::create(kPlotSize, kPlotSize);
    if (!image) return fail(image.status());
    const Status drawn = nav::draw_polar_plot(scan, options.max_range_m, image->mutable_view());
    if (!drawn.is_ok()) return fail(drawn);
    const Status written = codecs::write_png_rgb(args.get("plot"), image->view());
    if (!written.is_ok()) return fail(written);
  }
  if (args.flag("json")) {
    print_sectors_json(scan, fs->diagnostics());
  } else {
    print_sectors_table(scan, fs->diagnostics());
  }
  return 0;
}

}  // namespace panonav::app
