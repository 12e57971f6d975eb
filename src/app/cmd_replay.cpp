// SPDX-License-Identifier: Apache-2.0
// `panonav replay [--model MODEL] [--frames DIR] --out OUTDIR [--threads N] [--config FILE]`:
// every frame of a folder through the daemon's per-frame path (preprocess, inference, sectors,
// CAN encoding), one after the other so that none is dropped. Prints one line per frame,
// writes OUTDIR/can.log (`candump -L` format: canplayer replays it onto a bus),
// OUTDIR/NNNNNN_overlay.png (app/overlay_renderer.hpp), OUTDIR/latency.png and OUTDIR/index.html
// (app/replay_report.hpp), and scores the sectors where a scene has ground truth. With --cloud
// also OUTDIR/NNNNNN_cloud.ply, the frame in the robot frame (app/ply_file.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/daemon_config.hpp"
#include "app/data_dir.hpp"
#include "app/latency_histogram.hpp"
#include "app/overlay_renderer.hpp"
#include "app/perception.hpp"
#include "app/ply_file.hpp"
#include "app/replay_frames.hpp"
#include "app/replay_report.hpp"
#include "app/scan_summary.hpp"
#include "app/scene_options.hpp"
#include "app/self_mask_file.hpp"
#include "can/can_log_bus.hpp"
#include "codecs/image_file.hpp"
#include "eval/scene_meta.hpp"
#include "eval/sector_errors.hpp"
#include "kernels/dispatch.hpp"
#include "panonav/can_scan_sender.hpp"
#include "vision/preprocessor.hpp"

namespace panonav::app {
namespace {

// The int8 file of the default model, trained on photoreal rooms (models/README.md): what the
// main job runs. The first demo model stays beside it for comparison.
constexpr const char* kDefaultModel = "models/room-lite-int8.safetensors";
// Replayed frames are stamped as if they came at 30 frames per second.
constexpr std::uint64_t kFrameNs = 33333333;

Result<std::string> resolve_model(const Args& args, const std::optional<DaemonConfig>& config) {
  if (args.has("model")) return args.get("model");
  if (config && config->model.path != ModelConfig().path) return config->model.path;
  if (std::string p = find_data_file(kDefaultModel); !p.empty()) return p;
  return not_found(std::string("the default model ") + kDefaultModel + " is neither here nor in " +
                   installed_data_dir() + " (run from the source tree, or pass --model FILE)");
}

// "nearest obstacle 1.17 m at -95.0 deg, free 12/72"
std::string describe_scan(const SectorScan& scan) {
  const int free = count_sectors(scan).free;
  char buf[160];
  if (const std::optional<NearestObstacle> n = nearest_obstacle(scan)) {
    std::snprintf(buf, sizeof buf, "nearest obstacle %.2f m at %.1f deg, free %d/%d",
                  static_cast<double>(n->range_m), n->bearing_deg, free, scan.count);
  } else {
    std::snprintf(buf, sizeof buf, "no obstacle, free %d/%d", free, scan.count);
  }
  return buf;
}

// The model's name as the caption shows it: its file name (the folder says nothing of the model).
std::string file_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

bool same_options(const nav::FreeSpaceOptions& a, const nav::FreeSpaceOptions& b) {
  return a.sectors == b.sectors && a.mount_height_m == b.mount_height_m &&
         a.pitch_rad == b.pitch_rad && a.roll_rad == b.roll_rad &&
         a.min_obstacle_height_m == b.min_obstacle_height_m &&
         a.robot_height_m == b.robot_height_m && a.max_range_m == b.max_range_m;
}

class Replayer {
 public:
  // cloud: also each frame's point cloud, coloured so. model_name and class_names label the
  // overlays.
  Replayer(Engine& engine, nav::FreeSpaceOptions base, CanScanSender& sender, std::string out,
           std::optional<CloudColors> cloud, std::string model_name,
           std::vector<std::string> class_names)
      : engine_(engine),
        base_(base),
        sender_(sender),
        out_(std::move(out)),
        cloud_(cloud),
        model_name_(std::move(model_name)),
        class_names_(std::move(class_names)) {}

  // Runs one frame and keeps its row for the index page, whether it ran or not.
  Status frame(std::size_t index, const ReplayFrame& f) {
    ReplayRow row;
    row.index = index;
    row.name = f.name;
    const Status s = run_frame(index, f, row);
    rows_.push_back(std::move(row));
    return s;
  }
  // Why the last frame was skipped, as printed.
  void mark_skipped(const std::string& why) { rows_.back().skipped = why; }

  // The run's last line, as printed and as the index page repeats it.
  std::string summary(std::size_t frames) const {
    LatencyHistogram::Snapshot s;
    latency_.snapshot(&s);
    char buf[256];
    std::snprintf(buf, sizeof buf, "%zu frames: latency p50 %.1f ms, p99 %.1f ms, max %.1f ms",
                  frames, s.percentile_ms(50), s.percentile_ms(99), s.max_ms);
    std::string line = buf;
    if (scored_ > 0) {
      std::snprintf(buf, sizeof buf,
                    "; sector error over %zu scenes: mean of medians %.3f m, mean %.3f m", scored_,
                    median_sum_ / static_cast<double>(scored_),
                    mean_sum_ / static_cast<double>(scored_));
      line += buf;
    }
    return line +
           (overlay_available() ? "; CAN log, overlays and index.html in "
                                : "; CAN log and index.html in ") +
           out_;
  }

  // OUTDIR/latency.png (where this build draws) and OUTDIR/index.html, after the last frame.
  // `inputs`: what the run read, never to be overwritten.
  Status write_report(const std::string& heading, const std::string& summary,
                      std::span<const std::string> inputs) const {
    ReplayPage page;
    page.heading = heading;
    page.summary = summary;
    page.rows = rows_;
    LatencyHistogram::Snapshot s;
    latency_.snapshot(&s);
    return write_replay_report(out_, std::move(page), s.percentile_ms(50), s.percentile_ms(99),
                               inputs);
  }

 private:
  Status run_frame(std::size_t index, const ReplayFrame& f, ReplayRow& row) {
    PANONAV_ASSIGN_OR_RETURN(vision::RgbImage image, codecs::read_image_file(f.image));
    std::optional<eval::SceneMeta> meta;
    if (!f.truth.empty()) {
      PANONAV_ASSIGN_OR_RETURN(eval::SceneMeta m, eval::read_scene_meta(f.truth));
      meta = std::move(m);
    }
    const nav::FreeSpaceOptions options = meta ? scene_free_space_options(base_, *meta) : base_;
    PANONAV_RETURN_IF_ERROR(prepare(image, options));

    // Timed: what the daemon does between getting a frame and its last CAN frame.
    const auto t0 = std::chrono::steady_clock::now();
    const int w = perception_->input_width(), h = perception_->input_height();
    PANONAV_RETURN_IF_ERROR(
        pre_->process(image.data(), image.row_stride() * static_cast<std::size_t>(image.height()),
                      {input_.data(), w, h, static_cast<std::size_t>(w) * 3}));
    SectorScan scan;
    PANONAV_RETURN_IF_ERROR(perception_->run(input_.data(), scan));
    scan.sequence = static_cast<std::uint32_t>(index);
    scan.timestamp_ns = index * kFrameNs;
    PANONAV_RETURN_IF_ERROR(sender_.send(scan));
    const auto t1 = std::chrono::steady_clock::now();
    const std::int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
    latency_.add(ns);
    row.latency_ms = static_cast<double>(ns) * 1e-6;
    row.sectors = scan.count;
    row.counts = count_sectors(scan);
    row.nearest = nearest_obstacle(scan);
    PANONAV_RETURN_IF_ERROR(sender_.send_status(0, static_cast<std::uint32_t>(ns / 1000000)));

    char head[64];
    std::snprintf(head, sizeof head, "[%zu] ", index);
    std::string line(head);
    line += f.name;
    std::snprintf(head, sizeof head, ": %.1f ms, ", static_cast<double>(ns) * 1e-6);
    line += head;
    line += describe_scan(scan);
    if (meta) PANONAV_RETURN_IF_ERROR(score(scan, *meta, &line, &row));
    std::printf("%s\n", line.c_str());

    const std::string inputs[] = {f.image};
    char name[32];
    if (overlay_available()) {
      OverlayInputs in;
      in.rgb = {input_.data(), w, h, static_cast<std::size_t>(w) * 3};
      in.outputs = perception_->outputs();
      in.scan = &scan;
      in.diagnostics = &perception_->diagnostics();
      in.class_names = class_names_;
      in.footprint = options.footprint;
      in.caption = {f.name, index, scan.timestamp_ns, row.latency_ms, model_name_};
      RgbImage canvas;
      PANONAV_RETURN_IF_ERROR(draw_overlay(in, canvas));
      std::snprintf(name, sizeof name, "%06zu_overlay.png", index);
      PANONAV_RETURN_IF_ERROR(codecs::write_png_rgb(out_ + "/" + name, canvas.view(), inputs));
      row.overlay = name;
    }
    if (!cloud_) return Status::ok();
    // The scene's mount (options) and the scale this frame's sectors used.
    const InferenceOutputs& o = perception_->outputs();
    const auto ow = static_cast<std::size_t>(o.width);
    CloudFrame frame;
    frame.depth = {o.depth, o.width, o.height, ow};
    frame.labels = {o.labels, o.width, o.height, ow};
    frame.rgb = o.width == w && o.height == h ? input_.data() : nullptr;
    frame.mount = options;
    frame.depth_scale = perception_->diagnostics().depth_scale;
    std::snprintf(name, sizeof name, "/%06zu_cloud.ply", index);
    return write_cloud(out_ + name, frame, *cloud_, inputs).status();
  }

  // (Re)builds what depends on the frame size and the sector options; not timed.
  Status prepare(const vision::RgbImage& image, const nav::FreeSpaceOptions& options) {
    if (!perception_ || !same_options(options, perception_->options())) {
      PANONAV_ASSIGN_OR_RETURN(Perception p, Perception::create(engine_, options));
      perception_.emplace(std::move(p));
      input_.assign(static_cast<std::size_t>(p_w()) * p_h() * 3, 0.0f);
    }
    if (!pre_ || pre_->options().width != image.width() ||
        pre_->options().height != image.height()) {
      vision::PreprocessOptions po;
      po.format = PixelFormat::kRgb24;
      po.width = image.width();
      po.height = image.height();
      po.target_width = p_w();
      po.target_height = p_h();
      // The engine's ISA for the preprocessing loops too, so that --isa picks both.
      if (auto isa = kernels::parse_isa(engine_.isa_name())) po.isa = *isa;
      PANONAV_ASSIGN_OR_RETURN(vision::Preprocessor pre, vision::Preprocessor::create(po));
      pre_.emplace(std::move(pre));
    }
    return Status::ok();
  }
  int p_w() const { return perception_->input_width(); }
  int p_h() const { return perception_->input_height(); }

  Status score(const SectorScan& scan, const eval::SceneMeta& meta, std::string* line,
               ReplayRow* row) {
    if (meta.truth.count != scan.count) {
      return invalid_argument("ground truth has " + std::to_string(meta.truth.count) +
                              " sectors but the scan has " + std::to_string(scan.count));
    }
    PANONAV_ASSIGN_OR_RETURN(eval::SectorErrors errors,
                             eval::SectorErrors::create(static_cast<std::size_t>(scan.count)));
    PANONAV_RETURN_IF_ERROR(errors.add(scan, meta.truth, meta.max_range_m));
    const eval::SectorMetrics m = errors.result();
    char buf[96];
    std::snprintf(buf, sizeof buf, ", sector error median %.3f m mean %.3f m", m.median_m,
                  m.mean_m);
    *line += buf;
    row->error_median_m = m.median_m;
    row->error_mean_m = m.mean_m;
    if (m.count > 0) {
      median_sum_ += m.median_m;
      mean_sum_ += m.mean_m;
      ++scored_;
    }
    return Status::ok();
  }

  Engine& engine_;
  nav::FreeSpaceOptions base_;
  CanScanSender& sender_;
  std::string out_;
  std::optional<CloudColors> cloud_;
  std::string model_name_;
  std::vector<std::string> class_names_;
  std::vector<ReplayRow> rows_;
  std::optional<Perception> perception_;
  std::optional<vision::Preprocessor> pre_;
  std::vector<float> input_;
  LatencyHistogram latency_;
  std::size_t scored_ = 0;
  double median_sum_ = 0, mean_sum_ = 0;
};

}  // namespace

int cmd_replay(const Args& args) {
  std::optional<DaemonConfig> config;
  if (args.has("config")) {
    auto c = read_daemon_config(args.get("config"));
    if (!c) return fail(c.status());
    config = std::move(*c);
  }
  const DaemonConfig settings = config ? *config : DaemonConfig{};
  auto threads = args.get_int_or("threads", settings.model.threads);
  if (!threads) return fail(threads.status());
  auto model_path = resolve_model(args, config);
  if (!model_path) return fail(model_path.status());
  // The default folder, data/scenes, from here or from the installed tree.
  std::string frames_dir = args.get("frames");
  if (!args.has("frames")) {
    if (std::string d = find_data_file(frames_dir); !d.empty()) frames_dir = d;
  }
  auto frames = list_replay_frames(frames_dir);
  if (!frames) return fail(frames.status());
  std::optional<CloudColors> cloud;
  if (args.has("cloud") || args.has("cloud-colors")) {
    auto colors = parse_cloud_colors(args.get("cloud-colors"));
    if (!colors) return usage_error(colors.status(), args.spec());
    if (args.has("cloud")) cloud = *colors;
  }
  const std::string out = args.get("out");
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return fail(io_error("cannot create output folder '" + out + "': " + ec.message()));

  auto model = Model::load(*model_path);
  if (!model) return fail(model.status());
  EngineOptions eo;
  eo.threads = *threads;
  eo.isa = settings.model.isa;
  auto engine = Engine::create(*model, eo);
  if (!engine) return fail(engine.status());

  // A fresh log each run: the writer appends.
  const std::string log_path = out + "/can.log";
  std::filesystem::remove(log_path, ec);
  auto bus = CanLogBus::create_writer(log_path, settings.can.interface);
  if (!bus) return fail(bus.status());
  CanScanSenderOptions so;
  so.base_id = settings.can.base_id;
  so.fd = settings.can.fd;
  CanScanSender sender(*bus, so);

  char numbers[96];
  std::snprintf(numbers, sizeof numbers, " (%dx%d, %d thread(s), %s)", model->config().input_w,
                model->config().input_h, engine->threads(), engine->isa_name());
  const std::string heading = "replay: " + std::to_string(frames->size()) + " frames from " +
                              frames_dir + ", model " + *model_path + numbers;
  std::printf("%s\n", heading.c_str());
  // The mask image once, at the model's map size: FreeSpace is rebuilt per scene, the body is
  // not, and a missing mask is the run's error, not every frame's.
  nav::FreeSpaceOptions base = settings.free_space;
  std::vector<std::uint8_t> mask;
  if (Status s = attach_self_mask(base, model->config().input_w, model->config().input_h, &mask);
      !s) {
    return fail(s);
  }
  // Whatever path the run leaves by, after its last picture.
  struct ReleaseDrawingCaches {
    ~ReleaseDrawingCaches() { release_drawing_caches(); }
  } release_caches;
  Replayer replayer(*engine, base, sender, out, cloud, file_name(*model_path),
                    model->config().class_names);
  if (!overlay_available()) {
    std::printf("replay: no overlays: this panonav was built without cairo\n");
  }
  // A frame that cannot be processed is named, skipped and counted; the frames after it still
  // run, the stop scan still ends can.log, and the exit status says that frames were skipped.
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < frames->size(); ++i) {
    const ReplayFrame& f = (*frames)[i];
    const Status s = replayer.frame(i, f);
    if (s.is_ok()) continue;
    ++skipped;
    // Most messages already start with the file's path; name it only where one does not.
    const bool named = s.message().find(f.name) != std::string::npos;
    const std::string why = (named ? "" : f.image + ": ") + s.message();
    std::printf("[%zu] %s: skipped: %s\n", i, f.name.c_str(), why.c_str());
    replayer.mark_skipped(why);
  }
  const Status stopped = sender.send_stop();
  const Status flushed = bus->flush();
  if (!stopped.is_ok()) return fail(stopped);
  if (!flushed.is_ok()) return fail(flushed);
  const std::string summary = replayer.summary(frames->size() - skipped);
  std::printf("%s\n", summary.c_str());
  // The page and the plot only after the log is complete: a reader of can.log need not wait.
  std::vector<std::string> inputs = {*model_path};
  for (const ReplayFrame& f : *frames) inputs.push_back(f.image);
  if (Status s = replayer.write_report(heading, summary, inputs); !s) return fail(s);
  if (skipped > 0) {
    return fail(data_loss(std::to_string(skipped) + " of " + std::to_string(frames->size()) +
                          " frames could not be processed (named above); the others were"));
  }
  return 0;
}

}  // namespace panonav::app
