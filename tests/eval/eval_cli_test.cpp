// SPDX-License-Identifier: Apache-2.0
// `panonav eval` as a user runs it: scenes rendered by panonav-scenegen at the tiny model's size,
// the JSON report's keys, ranges and counts, agreement with `panonav infer` on the same scene
// scored by hand, and bad input named in the error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/npy.hpp"
#include "common/run_command.hpp"
#include "eval/scene_folder.hpp"
#include "eval/scene_images.hpp"
#include "model/json.hpp"

namespace panonav {
namespace {

namespace fs = std::filesystem;

const std::string kCli = PANONAV_CLI_PATH;
const std::string kScenegen = PANONAV_SCENEGEN_PATH;
const std::string kModel = std::string(PANONAV_FIXTURE_DIR) + "/parity/tiny18/model.safetensors";
constexpr int kWidth = 128;  // the tiny model's input size
constexpr int kHeight = 64;
constexpr int kScenes = 3;
constexpr int kSectors = 72;  // scenegen's default count

class EvalCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ =
        new fs::path(fs::temp_directory_path() / ("panonav_eval_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    const auto r = render("scenes", kScenes, kWidth, kHeight);
    ASSERT_EQ(r.code, 0) << r.out;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
    root_ = nullptr;
  }

  static testing::CommandOutcome render(const std::string& name, int count, int w, int h) {
    return testing::run_command(kScenegen + " --seed 11 --count " + std::to_string(count) +
                                " --width " + std::to_string(w) + " --height " + std::to_string(h) +
                                " --out " + (*root_ / name).string());
  }
  static std::string dir(const std::string& name) { return (*root_ / name).string(); }
  static testing::CommandOutcome eval(const std::string& args) {
    return testing::run_command(kCli + " eval " + args);
  }
  // A copy of the rendered scenes to damage.
  static std::string copy_scenes(const std::string& name) {
    fs::remove_all(*root_ / name);
    fs::copy(*root_ / "scenes", *root_ / name);
    return dir(name);
  }

  static fs::path* root_;
};

fs::path* EvalCli::root_ = nullptr;

json::Value parse_json(const std::string& text) {
  auto v = json::parse(text);
  EXPECT_TRUE(v.is_ok()) << v.status().to_string() << "\n" << text;
  return v.is_ok() ? std::move(v).value() : json::Value();
}

double number(const json::Value& doc, const char* key) {
  const json::Value* v = doc.find(key);
  EXPECT_NE(v, nullptr) << key;
  EXPECT_TRUE(v != nullptr && v->is_number()) << key;
  return v != nullptr && v->is_number() ? v->as_double() : std::nan("");
}

TEST_F(EvalCli, JsonReportHasEveryKeyInRange) {
  const auto r = eval(kModel + " " + dir("scenes") + " --json --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const json::Value doc = parse_json(r.out);
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(number(doc, "frames"), kScenes);
  ASSERT_NE(doc.find("model"), nullptr);
  EXPECT_EQ(doc.find("model")->text(), kModel);
  ASSERT_NE(doc.find("precision"), nullptr);
  EXPECT_EQ(doc.find("precision")->text(), "fp32");
  EXPECT_GT(number(doc, "ms_per_frame"), 0.0);
  // Scenegen's rooms are closed and within 128 m: every pixel has depth and a class.
  EXPECT_EQ(number(doc, "depth_pixels"), kScenes * kWidth * kHeight);
  EXPECT_EQ(number(doc, "sector_count"), kScenes * kSectors);
  for (const char* key :
       {"mre", "mae", "rmse", "rmse_log", "sector_err_median_m", "sector_err_mean_m"}) {
    EXPECT_GE(number(doc, key), 0.0) << key;
  }
  EXPECT_GE(number(doc, "rmse"), number(doc, "mae"));
  EXPECT_LE(number(doc, "sector_err_median_m"), 10.0);  // both sides are capped at 10 m
  EXPECT_LE(number(doc, "sector_err_mean_m"), 10.0);
  for (const char* key :
       {"delta1", "delta2", "delta3", "miou", "macc", "floor_iou", "sector_overrun_fraction",
        "sector_phantom_fraction", "sector_unknown_fraction"}) {
    EXPECT_GE(number(doc, key), 0.0) << key;
    EXPECT_LE(number(doc, key), 1.0) << key;
  }
  EXPECT_LE(number(doc, "delta1"), number(doc, "delta2"));
  EXPECT_LE(number(doc, "delta2"), number(doc, "delta3"));
  const json::Value* iou = doc.find("class_iou");
  ASSERT_TRUE(iou != nullptr && iou->is_object());
  EXPECT_EQ(iou->members().size(), 13u);  // classes 1..13 by name
  ASSERT_NE(iou->find("floor"), nullptr);
  EXPECT_DOUBLE_EQ(iou->find("floor")->as_double(), number(doc, "floor_iou"));
  ASSERT_NE(doc.find("truth"), nullptr);
  EXPECT_TRUE(doc.find("truth")->is_null());
}

// --truth puts the scene's own depth or labels where the model's were: their metrics become
// exact, and the sectors change because they are computed from them.
TEST_F(EvalCli, TruthStandsInForTheModel) {
  const auto model = eval(kModel + " " + dir("scenes") + " --json");
  ASSERT_EQ(model.code, 0) << model.out;
  const json::Value m = parse_json(model.out);
  const auto depth = eval(kModel + " " + dir("scenes") + " --json --truth depth");
  ASSERT_EQ(depth.code, 0) << depth.out;
  const json::Value d = parse_json(depth.out);
  ASSERT_NE(d.find("truth"), nullptr);
  EXPECT_EQ(d.find("truth")->text(), "depth");
  EXPECT_EQ(number(d, "mre"), 0.0);
  EXPECT_EQ(number(d, "rmse_log"), 0.0);
  EXPECT_EQ(number(d, "delta1"), 1.0);
  EXPECT_EQ(number(d, "depth_pixels"), number(m, "depth_pixels"));
  EXPECT_EQ(number(d, "miou"), number(m, "miou"));  // the labels are still the model's
  EXPECT_EQ(number(d, "sector_count"), number(m, "sector_count"));
  EXPECT_NE(number(d, "sector_err_mean_m"), number(m, "sector_err_mean_m"));

  const auto labels = eval(kModel + " " + dir("scenes") + " --json --truth labels");
  ASSERT_EQ(labels.code, 0) << labels.out;
  const json::Value l = parse_json(labels.out);
  EXPECT_EQ(number(l, "miou"), 1.0);
  EXPECT_EQ(number(l, "macc"), 1.0);
  EXPECT_EQ(number(l, "mre"), number(m, "mre"));  // the depth is still the model's
  EXPECT_NE(number(l, "sector_err_mean_m"), number(m, "sector_err_mean_m"));

  // Both exact: what is left is the free-space estimator's own error against the scenes' exact
  // sectors (docs/SCENEGEN.md computes them analytically, not with FreeSpace): within 0.05 m
  // at this 128 x 64 size, where one pixel row is 2.8 degrees.
  const auto both = eval(kModel + " " + dir("scenes") + " --json --truth both");
  ASSERT_EQ(both.code, 0) << both.out;
  const json::Value b = parse_json(both.out);
  EXPECT_EQ(b.find("truth")->text(), "both");
  EXPECT_EQ(number(b, "mre"), 0.0);
  EXPECT_EQ(number(b, "miou"), 1.0);
  EXPECT_LE(number(b, "sector_err_median_m"), 0.05);
  EXPECT_LT(number(b, "sector_err_median_m"), number(m, "sector_err_median_m"));

  const auto table = eval(kModel + " " + dir("scenes") + " --truth depth --limit 1");
  ASSERT_EQ(table.code, 0) << table.out;
  EXPECT_NE(table.out.find("exact depth"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("overrun"), std::string::npos) << table.out;

  const auto bad = eval(kModel + " " + dir("scenes") + " --truth rgb");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--truth must be depth, labels or both, got 'rgb'"), std::string::npos)
      << bad.out;
  EXPECT_NE(bad.out.find("usage: panonav eval MODEL DIR"), std::string::npos) << bad.out;
}

TEST_F(EvalCli, LimitAndTable) {
  const auto r = eval(kModel + " " + dir("scenes") + " --json --limit 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const json::Value doc = parse_json(r.out);
  EXPECT_EQ(number(doc, "frames"), 2);
  EXPECT_EQ(number(doc, "sector_count"), 2 * kSectors);
  const auto t = eval(kModel + " " + dir("scenes"));
  ASSERT_EQ(t.code, 0) << t.out;
  for (const char* word : {"mIoU", "delta1", "floor IoU", "error median", "ms/frame", "window"}) {
    EXPECT_NE(t.out.find(word), std::string::npos) << word << "\n" << t.out;
  }
}

// Scene 0 through `panonav infer`, scored here by hand, against `panonav eval --limit 1`.
TEST_F(EvalCli, AgreesWithInferScoredByHand) {
  const std::string out = dir("infer0");
  const auto inf = testing::run_command(kCli + " infer " + kModel + " " + dir("scenes") +
                                        "/000000_rgb.png --out " + out);
  ASSERT_EQ(inf.code, 0) << inf.out;
  auto pred = testing::read_npy<float>(out + "/depth.npy");
  ASSERT_TRUE(pred.is_ok()) << pred.status().to_string();
  auto scenes = eval::list_scenes(dir("scenes"));
  ASSERT_TRUE(scenes.is_ok());
  eval::SceneImages gt = eval::SceneImages::create(kWidth, kHeight);
  ASSERT_TRUE(eval::read_scene_images(scenes->front(), gt).is_ok());
  double sum_abs = 0, within = 0, n = 0;
  for (std::size_t i = 0; i < gt.depth.size(); ++i) {
    if (!(gt.depth[i] > 0)) continue;
    const double p = std::max(1e-3, static_cast<double>(pred->data[i]));
    const double g = gt.depth[i];
    sum_abs += std::abs(p - g);
    within += std::max(p / g, g / p) < 1.25 ? 1 : 0;
    n += 1;
  }
  const auto r = eval(kModel + " " + dir("scenes") + " --json --limit 1");
  ASSERT_EQ(r.code, 0) << r.out;
  const json::Value doc = parse_json(r.out);
  EXPECT_EQ(number(doc, "depth_pixels"), n);
  // infer converts the input through its (identity) resize, eval divides by 255: the inputs may
  // differ in the last bit, hence a tolerance.
  EXPECT_NEAR(number(doc, "mae"), sum_abs / n, 1e-4 * (sum_abs / n));
  EXPECT_NEAR(number(doc, "delta1"), within / n, 2.0 / n);
}

TEST_F(EvalCli, BadInputIsNamed) {
  auto expect_fail = [](const testing::CommandOutcome& r, const std::string& needle) {
    EXPECT_NE(r.code, 0) << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << "wanted '" << needle << "' in\n" << r.out;
  };
  expect_fail(eval(kModel + " " + dir("nowhere")), dir("nowhere") + ": no such folder");
  fs::create_directories(*root_ / "empty");
  expect_fail(eval(kModel + " " + dir("empty")), "no scenes");

  ASSERT_EQ(render("small", 1, 64, 32).code, 0);
  const auto small = eval(kModel + " " + dir("small"));
  expect_fail(small, "000000.json: the scene is 64x32 but the model takes 128x64");
  expect_fail(small, "panonav-scenegen --width 128 --height 64");

  const std::string corrupt = copy_scenes("corrupt");
  std::ofstream(corrupt + "/000001_depth.png", std::ios::binary | std::ios::trunc) << "not a png";
  expect_fail(eval(kModel + " " + corrupt), corrupt + "/000001_depth.png");
  // Cut short: the rows are incomplete.
  const std::string cut = copy_scenes("truncated");
  const std::string depth = cut + "/000000_depth.png";
  fs::resize_file(depth, fs::file_size(depth) / 2);
  expect_fail(eval(kModel + " " + cut), depth + ": corrupt or truncated PNG");

  const std::string missing = copy_scenes("missing");
  fs::remove(missing + "/000002_labels.png");
  expect_fail(eval(kModel + " " + missing), missing + "/000002_labels.png: no such file");

  const std::string swapped = copy_scenes("swapped");
  fs::copy_file(swapped + "/000000_rgb.png", swapped + "/000000_labels.png",
                fs::copy_options::overwrite_existing);
  expect_fail(eval(kModel + " " + swapped), "000000_labels.png: a label image must be 8-bit grey");

  const std::string config = dir("mount.conf");
  std::ofstream(config) << "mount_height = 1.0\n";
  expect_fail(eval(kModel + " " + dir("scenes") + " --sectors-config " + config),
              "key 'mount_height' is taken from each scene's JSON");
  const std::string masked = dir("mask.conf");
  std::ofstream(masked) << "self_mask_image = body.png\n";
  expect_fail(eval(kModel + " " + dir("scenes") + " --sectors-config " + masked),
              "key 'self_mask_image' masks a robot's body, but scenegen scenes show none");
  expect_fail(eval(kModel + " " + dir("scenes") + " --sectors-config " + dir("none.conf")),
              "none.conf");
  expect_fail(eval("/nonexistent/model.safetensors " + dir("scenes")),
              "/nonexistent/model.safetensors");
  const auto usage = eval(kModel);
  EXPECT_EQ(usage.code, 2) << usage.out;
  EXPECT_NE(usage.out.find("usage: panonav eval MODEL DIR"), std::string::npos) << usage.out;
  expect_fail(eval(kModel + " " + dir("scenes") + " --limit 0"), "--limit");
}

TEST_F(EvalCli, TuningConfigIsAccepted) {
  // Estimator tuning (not the scene-defined keys) may come from a file: percentile 0 takes the
  // nearest obstacle point, which can only lower or keep each obstacle range.
  const std::string config = dir("tuning.conf");
  std::ofstream(config) << "percentile = 0\nmin_obstacle_pixels = 1\n";
  const auto r = eval(kModel + " " + dir("scenes") + " --json --sectors-config " + config);
  ASSERT_EQ(r.code, 0) << r.out;
  const json::Value doc = parse_json(r.out);
  EXPECT_EQ(number(doc, "sector_count"), kScenes * kSectors);
}

}  // namespace
}  // namespace panonav
