// SPDX-License-Identifier: Apache-2.0
// `panonav infer MODEL IMAGE --out DIR [--threads N] [--isa NAME] [--resize FILTER]`: one panorama
// through the engine, writing DIR/depth.npy (H x W, metres), DIR/logits.npy (C x H x W, as the
// network outputs them), DIR/labels.png (class ids), DIR/depth.png (colour map) and
// DIR/semantic.png (class colours). With --cloud FILE.ply also the frame as a coloured point
// cloud in the robot frame (app/ply_file.hpp), with the mount of --config and the depth scale
// FreeSpace fits to this frame, as the sectors would use them.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/network_input.hpp"
#include "app/ply_file.hpp"
#include "app/self_mask_file.hpp"
#include "base/file_io.hpp"
#include "codecs/image_file.hpp"
#include "codecs/npy_file.hpp"
#include "nav/free_space.hpp"
#include "nav/free_space_config.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"
#include "vision/colormap.hpp"
#include "vision/resize.hpp"

namespace panonav::app {
namespace {

constexpr const char* kOutputs[] = {"depth.npy", "logits.npy", "labels.png", "semantic.png",
                                    "depth.png"};

// Every output is checked before the engine runs, so a bad one (a symlink, an input) leaves
// nothing half-written; the writers check again as they replace each file.
Status check_outputs(const std::string& dir, std::span<const std::string> inputs) {
  for (const char* name : kOutputs) {
    PANONAV_RETURN_IF_ERROR(check_output_path(dir + "/" + name, inputs));
  }
  return Status::ok();
}

Status write_outputs(const std::string& dir, const InferenceOutputs& out,
                     std::span<const std::string> inputs) {
  const auto H = static_cast<std::size_t>(out.height);
  const auto W = static_cast<std::size_t>(out.width);
  const auto C = static_cast<std::size_t>(out.classes);
  const std::size_t depth_shape[2] = {H, W};
  PANONAV_RETURN_IF_ERROR(codecs::write_npy_f32(dir + "/depth.npy", depth_shape,
                                                std::span<const float>(out.depth, H * W), inputs));
  // The engine is NHWC; the network's (and PyTorch's) output layout is C x H x W.
  std::vector<float> chw(C * H * W);
  for (std::size_t p = 0; p < H * W; ++p) {
    for (std::size_t c = 0; c < C; ++c) chw[c * H * W + p] = out.logits[p * C + c];
  }
  const std::size_t logit_shape[3] = {C, H, W};
  PANONAV_RETURN_IF_ERROR(codecs::write_npy_f32(dir + "/logits.npy", logit_shape, chw, inputs));

  const vision::LabelView labels{out.labels, out.width, out.height, W};
  PANONAV_RETURN_IF_ERROR(codecs::write_png_gray(dir + "/labels.png", labels, inputs));

  PANONAV_ASSIGN_OR_RETURN(vision::RgbImage semantic,
                           vision::RgbImage::create(out.width, out.height));
  PANONAV_RETURN_IF_ERROR(vision::colorize_labels(labels, semantic.mutable_view()));
  PANONAV_RETURN_IF_ERROR(codecs::write_png_rgb(dir + "/semantic.png", semantic.view(), inputs));

  // Colour range: the 99th percentile, so one far outlier does not wash the map out.
  std::vector<float> sorted(out.depth, out.depth + H * W);
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() * 99 / 100),
                   sorted.end());
  const float max_m = std::max(0.1f, sorted[sorted.size() * 99 / 100]);
  PANONAV_ASSIGN_OR_RETURN(vision::RgbImage depth_rgb,
                           vision::RgbImage::create(out.width, out.height));
  const vision::DepthView depth{out.depth, out.width, out.height, W};
  PANONAV_RETURN_IF_ERROR(vision::colorize_depth(depth, max_m, depth_rgb.mutable_view()));
  return codecs::write_png_rgb(dir + "/depth.png", depth_rgb.view(), inputs);
}

// The cloud with the sectors' own mount and depth scale: FreeSpace runs on the outputs so the
// points are where the sectors put them (docs/SECTORS.md, "Depth scale").
Result<float> write_cloud_file(const std::string& path, nav::FreeSpaceOptions options,
                               const InferenceOutputs& out, const std::vector<float>& input,
                               const FredsnetConfig& cfg, CloudColors colors,
                               std::span<const std::string> inputs) {
  if (colors == CloudColors::kRgb && (cfg.input_w != out.width || cfg.input_h != out.height)) {
    return invalid_argument("--cloud-colors rgb needs maps the network input's size");
  }
  std::vector<std::uint8_t> mask;
  PANONAV_RETURN_IF_ERROR(attach_self_mask(options, out.width, out.height, &mask));
  PANONAV_ASSIGN_OR_RETURN(nav::FreeSpace fs,
                           nav::FreeSpace::create(options, out.width, out.height));
  const auto W = static_cast<std::size_t>(out.width);
  const vision::DepthView depth{out.depth, out.width, out.height, W};
  const vision::LabelView labels{out.labels, out.width, out.height, W};
  SectorScan scan;
  PANONAV_RETURN_IF_ERROR(fs.compute(depth, labels, scan));
  CloudFrame frame;
  frame.depth = depth;
  frame.labels = labels;
  frame.rgb = input.data();
  frame.mount = options;
  frame.depth_scale = fs.diagnostics().depth_scale;
  PANONAV_ASSIGN_OR_RETURN(std::size_t points, write_cloud(path, frame, colors, inputs));
  std::printf("cloud: %zu points, depth scale %.3f -> %s\n", points,
              static_cast<double>(frame.depth_scale), path.c_str());
  return frame.depth_scale;
}

}  // namespace

int cmd_infer(const Args& args) {
  auto threads = args.get_int("threads");
  if (!threads) return fail(threads.status());
  auto filter = parse_resize_filter(args.get("resize"));
  if (!filter) return fail(filter.status());
  const std::string& model_path = args.positional()[0];
  const std::string& image_path = args.positional()[1];
  const std::string dir = args.get("out");
  const std::string cloud = args.get("cloud");
  auto colors = parse_cloud_colors(args.get("cloud-colors"));
  if (!colors) return usage_error(colors.status(), args.spec());
  nav::FreeSpaceOptions mount;
  if (args.has("config")) {
    auto o = nav::read_free_space_config(args.get("config"));
    if (!o) return fail(o.status());
    mount = *o;
  }
  const std::string config = args.get("config");
  std::vector<std::string> inputs = {model_path, image_path};
  if (args.has("config")) inputs.push_back(config);
  if (!mount.self_mask_image.empty()) inputs.push_back(mount.self_mask_image);
  if (Status s = check_outputs(dir, inputs); !s) return fail(s);
  if (args.has("cloud")) {
    if (Status s = check_output_path(cloud, inputs); !s) return fail(s);
    // Nor onto one of the other outputs, which would be replaced after the cloud was written.
    std::error_code ec;
    const auto target = std::filesystem::weakly_canonical(cloud, ec);
    for (const char* name : kOutputs) {
      if (!ec && target == std::filesystem::weakly_canonical(dir + "/" + name, ec)) {
        return fail(invalid_argument("--cloud " + cloud + " is one of the outputs in " + dir));
      }
    }
  }

  auto model = Model::load(model_path);
  if (!model) return fail(model.status());
  auto image = codecs::read_image_file(image_path);
  if (!image) return fail(image.status());
  const FredsnetConfig& cfg = model->config();

  std::vector<float> input;
  if (Status s = image_to_network_input(*image, cfg.input_w, cfg.input_h, *filter, input); !s) {
    return fail(s);
  }

  auto engine_opts = engine_options(args);
  if (!engine_opts) return fail(engine_opts.status());
  EngineOptions opts = *engine_opts;
  auto engine = Engine::create(*model, opts);
  if (!engine) return fail(engine.status());
  InferenceOutputs out;
  const auto t0 = std::chrono::steady_clock::now();
  if (Status s = engine->run(input.data(), 0, &out); !s) return fail(s);
  const auto t1 = std::chrono::steady_clock::now();

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail(io_error("cannot create output folder '" + dir + "': " + ec.message()));
  if (Status s = write_outputs(dir, out, inputs); !s) return fail(s);
  if (args.has("cloud")) {
    auto written = write_cloud_file(cloud, mount, out, input, cfg, *colors, inputs);
    if (!written) return fail(written.status());
  }

  // A one-line summary: time, depth range and the most common classes.
  const std::size_t n = static_cast<std::size_t>(out.height) * out.width;
  std::vector<std::size_t> hist(static_cast<std::size_t>(out.classes), 0);
  for (std::size_t p = 0; p < n; ++p) ++hist[out.labels[p]];
  const auto [dmin, dmax] = std::minmax_element(out.depth, out.depth + n);
  std::printf("%s: %dx%d -> %dx%d, %.1f ms (%d thread(s), %s), depth %.2f..%.2f m, classes",
              image_path.c_str(), image->width(), image->height(), out.width, out.height,
              std::chrono::duration<double, std::milli>(t1 - t0).count(), engine->threads(),
              engine->isa_name(), *dmin, *dmax);
  for (int k = 0; k < 3; ++k) {
    const auto it = std::max_element(hist.begin(), hist.end());
    if (*it == 0) break;
    const auto c = static_cast<std::size_t>(it - hist.begin());
    const std::string name = c < cfg.class_names.size() ? cfg.class_names[c] : std::to_string(c);
    std::printf(" %s %.1f%%", name.c_str(),
                100.0 * static_cast<double>(*it) / static_cast<double>(n));
    *it = 0;
  }
  std::printf(" -> %s\n", dir.c_str());
  return 0;
}

}  // namespace panonav::app
