// SPDX-License-Identifier: Apache-2.0
// The C++ accumulator against the Python metrics (tools/fredsnet/metrics.py) on the committed
// fixture tests/fixtures/eval/ (made by tools/make_eval_fixture.py): every metric to 1e-9
// relative.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "common/npy.hpp"
#include "eval/metrics.hpp"
#include "model/json.hpp"

namespace panonav::eval {
namespace {

const std::string kDir = std::string(PANONAV_FIXTURE_DIR) + "/eval/";

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

template <typename T>
testing::NpyArray<T> load(int frame, const std::string& name) {
  const std::string path = kDir + "frame" + std::to_string(frame) + "_" + name + ".npy";
  auto a = testing::read_npy<T>(path);
  EXPECT_TRUE(a.is_ok()) << a.status().to_string();
  return a.is_ok() ? std::move(a).value() : testing::NpyArray<T>{};
}

SectorScan scan_of(const testing::NpyArray<std::uint8_t>& state,
                   const testing::NpyArray<float>& range) {
  SectorScan s;
  s.count = static_cast<int>(state.size());
  for (std::size_t i = 0; i < state.size(); ++i) {
    s.sectors[i].state = static_cast<SectorState>(state.data[i]);
    s.sectors[i].range_m = range.data[i];
  }
  return s;
}

// `want` is a number, or null for "no data" (NaN here).
void expect_close(const json::Value& want, double got, const std::string& what) {
  if (want.is_null()) {
    EXPECT_TRUE(std::isnan(got)) << what << ": expected no value, got " << got;
    return;
  }
  ASSERT_TRUE(want.is_number()) << what;
  const double w = want.as_double();
  EXPECT_LE(std::abs(got - w), 1e-9 * std::max(std::abs(w), 1e-300))
      << what << ": C++ " << got << ", Python " << w;
}

TEST(MetricsGolden, MatchesThePythonMetrics) {
  auto doc = json::parse(read_text(kDir + "golden.json"));
  ASSERT_TRUE(doc.is_ok()) << doc.status().to_string();
  const int classes = static_cast<int>(*doc->find("num_classes")->as_int64());
  const int floor = static_cast<int>(*doc->find("floor_class")->as_int64());
  const double max_range = doc->find("max_range_m")->as_double();
  const int frames = static_cast<int>(*doc->find("frames")->as_int64());
  const json::Value& g = *doc->find("metrics");

  auto metrics = Metrics::create(classes, floor, 1000, 1 << 20);
  ASSERT_TRUE(metrics.is_ok()) << metrics.status().to_string();
  for (int f = 0; f < frames; ++f) {
    const auto pd = load<float>(f, "pred_depth");
    const auto gd = load<float>(f, "gt_depth");
    const auto pl = load<std::uint8_t>(f, "pred_labels");
    const auto gl = load<std::uint8_t>(f, "gt_labels");
    ASSERT_EQ(gd.shape.size(), 2u);
    const int h = static_cast<int>(gd.dim(0));
    const int w = static_cast<int>(gd.dim(1));
    const auto stride = static_cast<std::size_t>(w);
    ASSERT_TRUE(metrics
                    ->add_frame({pd.data.data(), w, h, stride}, {gd.data.data(), w, h, stride},
                                {pl.data.data(), w, h, stride}, {gl.data.data(), w, h, stride})
                    .is_ok());
    const SectorScan pred =
        scan_of(load<std::uint8_t>(f, "pred_sector_state"), load<float>(f, "pred_sector_range"));
    const SectorScan truth =
        scan_of(load<std::uint8_t>(f, "gt_sector_state"), load<float>(f, "gt_sector_range"));
    ASSERT_TRUE(metrics->add_sectors(pred, truth, max_range).is_ok());
  }
  const MetricsResult r = metrics->result();
  EXPECT_EQ(static_cast<std::int64_t>(r.frames), *g.find("frames")->as_int64());
  EXPECT_EQ(static_cast<std::int64_t>(r.depth.pixels), *g.find("depth_pixels")->as_int64());
  EXPECT_EQ(static_cast<std::int64_t>(r.sectors.count), *g.find("sector_count")->as_int64());
  EXPECT_EQ(r.semantic.classes_present, *g.find("classes_present")->as_int64());
  expect_close(*g.find("mre"), r.depth.mre, "mre");
  expect_close(*g.find("mae"), r.depth.mae, "mae");
  expect_close(*g.find("rmse"), r.depth.rmse, "rmse");
  expect_close(*g.find("rmse_log"), r.depth.rmse_log, "rmse_log");
  expect_close(*g.find("delta1"), r.depth.delta[0], "delta1");
  expect_close(*g.find("delta2"), r.depth.delta[1], "delta2");
  expect_close(*g.find("delta3"), r.depth.delta[2], "delta3");
  expect_close(*g.find("mre_median_scaled"), r.depth_median_scaled.mre, "mre_median_scaled");
  expect_close(*g.find("delta1_median_scaled"), r.depth_median_scaled.delta[0],
               "delta1_median_scaled");
  expect_close(*g.find("miou"), r.semantic.miou, "miou");
  expect_close(*g.find("macc"), r.semantic.macc, "macc");
  expect_close(*g.find("floor_iou"), r.semantic.floor_iou, "floor_iou");
  expect_close(*g.find("sector_err_median_m"), r.sectors.median_m, "sector_err_median_m");
  expect_close(*g.find("sector_err_mean_m"), r.sectors.mean_m, "sector_err_mean_m");
  // Counts over a few dozen sectors: equal, not just close, or a boundary case fell differently.
  EXPECT_EQ(r.sectors.overrun_fraction, g.find("sector_overrun_fraction")->as_double());
  EXPECT_EQ(r.sectors.phantom_fraction, g.find("sector_phantom_fraction")->as_double());
  EXPECT_EQ(r.sectors.unknown_fraction, g.find("sector_unknown_fraction")->as_double());
  const auto& iou = g.find("class_iou")->items();
  const auto& acc = g.find("class_acc")->items();
  ASSERT_EQ(iou.size(), static_cast<std::size_t>(classes));
  ASSERT_EQ(acc.size(), static_cast<std::size_t>(classes));
  for (int c = 1; c < classes; ++c) {
    expect_close(iou[static_cast<std::size_t>(c)], metrics->confusion().iou(c),
                 "class_iou[" + std::to_string(c) + "]");
    expect_close(acc[static_cast<std::size_t>(c)], metrics->confusion().accuracy(c),
                 "class_acc[" + std::to_string(c) + "]");
  }
}

}  // namespace
}  // namespace panonav::eval
