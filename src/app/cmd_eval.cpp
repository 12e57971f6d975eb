// SPDX-License-Identifier: Apache-2.0
// `panonav eval MODEL DIR [--json] [--threads N] [--limit N] [--sectors-config FILE]
// [--isa NAME] [--truth depth|labels]`: runs the engine over every scene of a panonav-scenegen
// folder and reports depth, semantic and free-space sector accuracy against the scenes' exact
// ground truth (docs/EVAL.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/json_text.hpp"
#include "app/scene_options.hpp"
#include "eval/metrics.hpp"
#include "eval/scene_folder.hpp"
#include "eval/scene_images.hpp"
#include "eval/scene_meta.hpp"
#include "nav/free_space.hpp"
#include "nav/free_space_config.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"

namespace panonav::app {
namespace {

// The sector options the truth was computed with and the mount come from each scene's JSON;
// a config file that also sets them would make prediction and truth disagree by construction.
Status check_sectors_config(const nav::FreeSpaceOptions& o, const std::string& path) {
  const nav::FreeSpaceOptions d;
  struct Field {
    const char* key;
    bool changed;
  };
  const Field taken_from_scene[] = {
      {"sectors", o.sectors != d.sectors},
      {"mount_height", o.mount_height_m != d.mount_height_m},
      {"roll_deg", o.roll_rad != d.roll_rad},
      {"pitch_deg", o.pitch_rad != d.pitch_rad},
      {"yaw_deg", o.yaw_rad != d.yaw_rad},
      {"offset_x", o.offset_x_m != d.offset_x_m},
      {"offset_y", o.offset_y_m != d.offset_y_m},
      {"min_obstacle_height", o.min_obstacle_height_m != d.min_obstacle_height_m},
      {"robot_height", o.robot_height_m != d.robot_height_m},
      {"max_range", o.max_range_m != d.max_range_m},
  };
  for (const Field& f : taken_from_scene) {
    if (f.changed) {
      return invalid_argument(path + ": key '" + f.key +
                              "' is taken from each scene's JSON by eval; remove it");
    }
  }
  if (o.footprint.count > 0) {
    return invalid_argument(path +
                            ": key 'footprint' makes sectors report clearance, which the "
                            "ground truth (ranges from the centre) cannot be compared with");
  }
  if (!o.self_mask_image.empty()) {
    return invalid_argument(path +
                            ": key 'self_mask_image' masks a robot's body, but scenegen scenes "
                            "show none; remove it");
  }
  if (o.temporal_alpha != 1.0f) {
    return invalid_argument(path +
                            ": key 'temporal_alpha' filters across frames, but the scenes "
                            "are unrelated; remove it");
  }
  return Status::ok();
}

// What `--truth` substitutes for the model's output before the sectors are computed, so that
// sector error can be put down to the depth, the labels or the free-space fusion itself.
enum class Truth { kNone, kDepth, kLabels, kBoth };

Result<Truth> parse_truth(const Args& args) {
  if (!args.has("truth")) return Truth::kNone;
  const std::string v = args.get("truth");
  if (v == "depth") return Truth::kDepth;
  if (v == "labels") return Truth::kLabels;
  if (v == "both") return Truth::kBoth;
  return invalid_argument("--truth must be depth, labels or both, got '" + v + "'");
}

const char* truth_name(Truth t) {
  switch (t) {
    case Truth::kDepth:
      return "depth";
    case Truth::kLabels:
      return "labels";
    case Truth::kBoth:
      return "both";
    case Truth::kNone:
      break;
  }
  return "";
}

Result<int> floor_class(const FredsnetConfig& cfg, const std::string& model_path) {
  for (std::size_t c = 1; c < cfg.class_names.size(); ++c) {
    if (cfg.class_names[c] == "floor") return static_cast<int>(c);
  }
  return invalid_argument(model_path + ": the model has no class named 'floor'");
}

struct Run {
  eval::MetricsResult metrics;
  double ms_total = 0;
  std::vector<double> class_iou, class_acc;
  std::vector<std::uint64_t> class_pixels;
};

class Evaluator {
 public:
  Evaluator(Engine& engine, const FredsnetConfig& cfg, const nav::FreeSpaceOptions& base,
            Truth truth)
      : engine_(engine), cfg_(cfg), base_(base), truth_(truth) {}

  Result<Run> run(const std::vector<eval::SceneFiles>& scenes, int floor) {
    const int w = cfg_.input_w;
    const int h = cfg_.input_h;
    PANONAV_ASSIGN_OR_RETURN(eval::SceneMeta first, read_meta(scenes.front()));
    const int sectors = first.truth.count;
    PANONAV_ASSIGN_OR_RETURN(
        eval::Metrics metrics,
        eval::Metrics::create(cfg_.num_classes, floor,
                              scenes.size() * static_cast<std::size_t>(sectors),
                              static_cast<std::size_t>(w) * static_cast<std::size_t>(h)));
    images_ = eval::SceneImages::create(w, h);
    input_.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0.0f);
    Run r;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      PANONAV_ASSIGN_OR_RETURN(eval::SceneMeta meta,
                               i == 0 ? Result<eval::SceneMeta>(first) : read_meta(scenes[i]));
      if (meta.truth.count != sectors) {
        return invalid_argument(scenes[i].json + ": " + std::to_string(meta.truth.count) +
                                " sectors, but " + scenes.front().json + " has " +
                                std::to_string(sectors) + "; one folder must use one count");
      }
      PANONAV_RETURN_IF_ERROR(frame(scenes[i], meta, metrics, r.ms_total));
    }
    r.metrics = metrics.result();
    const eval::ConfusionMatrix& cm = metrics.confusion();
    for (int c = 0; c < cm.num_classes(); ++c) {
      r.class_pixels.push_back(cm.gt_pixels(c));
      r.class_iou.push_back(c == 0 ? std::nan("") : cm.iou(c));
      r.class_acc.push_back(c == 0 ? std::nan("") : cm.accuracy(c));
    }
    return r;
  }

 private:
  Result<eval::SceneMeta> read_meta(const eval::SceneFiles& f) const {
    PANONAV_ASSIGN_OR_RETURN(eval::SceneMeta meta, eval::read_scene_meta(f.json));
    if (meta.width != cfg_.input_w || meta.height != cfg_.input_h) {
      return invalid_argument(f.json + ": the scene is " + std::to_string(meta.width) + "x" +
                              std::to_string(meta.height) + " but the model takes " +
                              std::to_string(cfg_.input_w) + "x" + std::to_string(cfg_.input_h) +
                              "; render the scenes at the model's size (panonav-scenegen --width " +
                              std::to_string(cfg_.input_w) + " --height " +
                              std::to_string(cfg_.input_h) + ")");
    }
    return meta;
  }

  Status frame(const eval::SceneFiles& f, const eval::SceneMeta& meta, eval::Metrics& metrics,
               double& ms_total) {
    PANONAV_RETURN_IF_ERROR(eval::read_scene_images(f, images_));
    for (std::size_t k = 0; k < input_.size(); ++k) {
      input_[k] = static_cast<float>(images_.rgb[k]) / 255.0f;
    }
    InferenceOutputs out;
    const auto t0 = std::chrono::steady_clock::now();
    PANONAV_RETURN_IF_ERROR(engine_.run(input_.data(), 0, &out));
    const auto t1 = std::chrono::steady_clock::now();
    ms_total += std::chrono::duration<double, std::milli>(t1 - t0).count();

    const int w = images_.width;
    const int h = images_.height;
    const auto stride = static_cast<std::size_t>(w);
    const vision::DepthView gt_depth{images_.depth.data(), w, h, stride};
    const vision::LabelView gt_labels{images_.labels.data(), w, h, stride};
    // The truth's invalid depth is NaN, which FreeSpace skips as it skips a model's bad pixels.
    const vision::DepthView pred_depth =
        truth_ == Truth::kDepth || truth_ == Truth::kBoth
            ? gt_depth
            : vision::DepthView{out.depth, out.width, out.height,
                                static_cast<std::size_t>(out.width)};
    const vision::LabelView pred_labels =
        truth_ == Truth::kLabels || truth_ == Truth::kBoth
            ? gt_labels
            : vision::LabelView{out.labels, out.width, out.height,
                                static_cast<std::size_t>(out.width)};
    PANONAV_RETURN_IF_ERROR(metrics.add_frame(pred_depth, gt_depth, pred_labels, gt_labels));

    auto fs = nav::FreeSpace::create(scene_free_space_options(base_, meta), pred_depth.width,
                                     pred_depth.height);
    if (!fs) return Status(fs.status().code(), f.json + ": " + fs.status().message());
    SectorScan scan;
    PANONAV_RETURN_IF_ERROR(fs->compute(pred_depth, pred_labels, scan));
    const Status s = metrics.add_sectors(scan, meta.truth, meta.max_range_m);
    if (!s) return Status(s.code(), f.json + ": " + s.message());
    return Status::ok();
  }

  Engine& engine_;
  const FredsnetConfig& cfg_;
  nav::FreeSpaceOptions base_;
  Truth truth_;
  eval::SceneImages images_;
  std::vector<float> input_;
};

// Finite values with enough digits to compare across runs; NaN ("no data") as null.
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void print_json(const Run& r, const std::string& model_path, const std::string& dir,
                const FredsnetConfig& cfg, const Engine& engine, Truth truth) {
  const eval::MetricsResult& m = r.metrics;
  const auto frames = static_cast<double>(m.frames);
  std::printf("{\"model\": %s, \"scenes\": %s, \"precision\": %s, \"isa\": %s, \"threads\": %d, ",
              json_quote(model_path).c_str(), json_quote(dir).c_str(),
              json_quote(precision_name(cfg.precision)).c_str(),
              json_quote(engine.isa_name()).c_str(), engine.threads());
  std::printf("\"truth\": %s, ",
              truth == Truth::kNone ? "null" : json_quote(truth_name(truth)).c_str());
  std::printf("\"frames\": %llu, \"ms_per_frame\": %s, \"depth_pixels\": %llu, ",
              static_cast<unsigned long long>(m.frames),
              json_number(frames > 0 ? r.ms_total / frames : std::nan("")).c_str(),
              static_cast<unsigned long long>(m.depth.pixels));
  std::printf("\"mre\": %s, \"mae\": %s, \"rmse\": %s, \"rmse_log\": %s, ",
              json_number(m.depth.mre).c_str(), json_number(m.depth.mae).c_str(),
              json_number(m.depth.rmse).c_str(), json_number(m.depth.rmse_log).c_str());
  std::printf("\"delta1\": %s, \"delta2\": %s, \"delta3\": %s, ",
              json_number(m.depth.delta[0]).c_str(), json_number(m.depth.delta[1]).c_str(),
              json_number(m.depth.delta[2]).c_str());
  const eval::DepthMetrics& ms = m.depth_median_scaled;
  std::printf(
      "\"mre_median_scaled\": %s, \"delta1_median_scaled\": %s, "
      "\"delta2_median_scaled\": %s, \"delta3_median_scaled\": %s, ",
      json_number(ms.mre).c_str(), json_number(ms.delta[0]).c_str(),
      json_number(ms.delta[1]).c_str(), json_number(ms.delta[2]).c_str());
  std::printf("\"miou\": %s, \"macc\": %s, \"floor_iou\": %s, \"classes_present\": %d, ",
              json_number(m.semantic.miou).c_str(), json_number(m.semantic.macc).c_str(),
              json_number(m.semantic.floor_iou).c_str(), m.semantic.classes_present);
  for (int pass = 0; pass < 2; ++pass) {
    std::printf("\"%s\": {", pass == 0 ? "class_iou" : "class_acc");
    const std::vector<double>& v = pass == 0 ? r.class_iou : r.class_acc;
    for (std::size_t c = 1; c < v.size(); ++c) {
      std::printf("%s%s: %s", c == 1 ? "" : ", ", json_quote(cfg.class_names[c]).c_str(),
                  json_number(v[c]).c_str());
    }
    std::printf("}, ");
  }
  std::printf("\"sector_count\": %llu, \"sector_err_median_m\": %s, \"sector_err_mean_m\": %s, ",
              static_cast<unsigned long long>(m.sectors.count),
              json_number(m.sectors.median_m).c_str(), json_number(m.sectors.mean_m).c_str());
  std::printf(
      "\"sector_overrun_fraction\": %s, \"sector_phantom_fraction\": %s, "
      "\"sector_unknown_fraction\": %s}\n",
      json_number(m.sectors.overrun_fraction).c_str(),
      json_number(m.sectors.phantom_fraction).c_str(),
      json_number(m.sectors.unknown_fraction).c_str());
}

// A table cell: "-" where there is no value (no pixel of the class anywhere).
std::string cell(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

void print_table(const Run& r, const std::string& model_path, const std::string& dir,
                 const FredsnetConfig& cfg, const Engine& engine, Truth truth) {
  const eval::MetricsResult& m = r.metrics;
  std::printf("model      %s (%s, %dx%d)\n", model_path.c_str(), precision_name(cfg.precision),
              cfg.input_w, cfg.input_h);
  std::printf("scenes     %llu from %s\n", static_cast<unsigned long long>(m.frames), dir.c_str());
  if (truth != Truth::kNone) {
    std::printf("truth      each scene's exact %s in place of the model's (--truth %s)\n",
                truth == Truth::kBoth ? "depth and labels" : truth_name(truth), truth_name(truth));
  }
  std::printf("engine     %.2f ms/frame mean (%d thread(s), %s kernels)\n",
              r.ms_total / static_cast<double>(m.frames), engine.threads(), engine.isa_name());
  std::printf("depth      MRE %.4f  MAE %.4f m  RMSE %.4f m  RMSElog %.4f  (%llu pixels)\n",
              m.depth.mre, m.depth.mae, m.depth.rmse, m.depth.rmse_log,
              static_cast<unsigned long long>(m.depth.pixels));
  std::printf("           delta1 %.4f  delta2 %.4f  delta3 %.4f\n", m.depth.delta[0],
              m.depth.delta[1], m.depth.delta[2]);
  std::printf("  median-scaled per frame: MRE %.4f  delta1 %.4f  delta2 %.4f  delta3 %.4f\n",
              m.depth_median_scaled.mre, m.depth_median_scaled.delta[0],
              m.depth_median_scaled.delta[1], m.depth_median_scaled.delta[2]);
  std::printf("semantic   mIoU %.4f  mAcc %.4f  floor IoU %.4f  (%d classes present)\n",
              m.semantic.miou, m.semantic.macc, m.semantic.floor_iou, m.semantic.classes_present);
  std::printf("sectors    error median %.3f m  mean %.3f m  (%llu sectors)\n", m.sectors.median_m,
              m.sectors.mean_m, static_cast<unsigned long long>(m.sectors.count));
  std::printf("           overrun %.4f  phantom %.4f  unknown %.4f\n\n", m.sectors.overrun_fraction,
              m.sectors.phantom_fraction, m.sectors.unknown_fraction);
  std::printf("%-12s %12s %8s %8s\n", "class", "gt pixels", "IoU", "Acc");
  for (std::size_t c = 1; c < r.class_iou.size(); ++c) {
    std::printf("%-12s %12llu %8s %8s\n", cfg.class_names[c].c_str(),
                static_cast<unsigned long long>(r.class_pixels[c]), cell(r.class_iou[c]).c_str(),
                cell(r.class_acc[c]).c_str());
  }
}

}  // namespace

int cmd_eval(const Args& args) {
  auto threads = args.get_int("threads");
  if (!threads) return fail(threads.status());
  auto limit = args.get_int_or("limit", 0);  // 0: every scene
  if (!limit) return fail(limit.status());
  auto truth = parse_truth(args);
  if (!truth) return usage_error(truth.status(), args.spec());
  const std::string& model_path = args.positional()[0];
  const std::string& dir = args.positional()[1];

  nav::FreeSpaceOptions base;
  if (args.has("sectors-config")) {
    const std::string path = args.get("sectors-config");
    auto parsed = nav::read_free_space_config(path);
    if (!parsed) return fail(parsed.status());
    if (Status s = check_sectors_config(*parsed, path); !s) return fail(s);
    base = *parsed;
  }
  auto scenes = eval::list_scenes(dir, static_cast<std::size_t>(*limit));
  if (!scenes) return fail(scenes.status());
  auto model = Model::load(model_path);
  if (!model) return fail(model.status());
  const FredsnetConfig& cfg = model->config();
  auto floor = floor_class(cfg, model_path);
  if (!floor) return fail(floor.status());

  auto engine_opts = engine_options(args);
  if (!engine_opts) return fail(engine_opts.status());
  EngineOptions opts = *engine_opts;
  auto engine = Engine::create(*model, opts);
  if (!engine) return fail(engine.status());
  Evaluator evaluator(*engine, cfg, base, *truth);
  auto run = evaluator.run(*scenes, *floor);
  if (!run) return fail(run.status());
  if (args.flag("json")) {
    print_json(*run, model_path, dir, cfg, *engine, *truth);
  } else {
    print_table(*run, model_path, dir, cfg, *engine, *truth);
  }
  return 0;
}

}  // namespace panonav::app
