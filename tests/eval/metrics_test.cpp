// SPDX-License-Identifier: Apache-2.0
// The accumulator on cases worked out by hand, its refusals, and that adding a frame allocates
// nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/alloc_counter.hpp"
#include "eval/metrics.hpp"

namespace panonav::eval {
namespace {

constexpr int kClasses = 14;
constexpr int kFloor = 9;
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

struct Frame {
  int w = 0, h = 0;
  std::vector<float> pred_depth, gt_depth;
  std::vector<std::uint8_t> pred_labels, gt_labels;

  vision::DepthView pd() const { return {pred_depth.data(), w, h, static_cast<std::size_t>(w)}; }
  vision::DepthView gd() const { return {gt_depth.data(), w, h, static_cast<std::size_t>(w)}; }
  vision::LabelView pl() const { return {pred_labels.data(), w, h, static_cast<std::size_t>(w)}; }
  vision::LabelView gl() const { return {gt_labels.data(), w, h, static_cast<std::size_t>(w)}; }
};

// One row of depths, every label floor.
Frame depth_row(std::vector<float> pred, std::vector<float> gt) {
  Frame f;
  f.w = static_cast<int>(gt.size());
  f.h = 1;
  f.pred_depth = std::move(pred);
  f.gt_depth = std::move(gt);
  f.pred_labels.assign(f.gt_depth.size(), kFloor);
  f.gt_labels.assign(f.gt_depth.size(), kFloor);
  return f;
}

Frame label_row(std::vector<std::uint8_t> pred, std::vector<std::uint8_t> gt) {
  Frame f;
  f.w = static_cast<int>(gt.size());
  f.h = 1;
  f.pred_labels = std::move(pred);
  f.gt_labels = std::move(gt);
  f.pred_depth.assign(f.gt_labels.size(), 1.0f);
  f.gt_depth.assign(f.gt_labels.size(), 1.0f);
  return f;
}

Metrics make(std::size_t sector_capacity = 64) {
  auto m = Metrics::create(kClasses, kFloor, sector_capacity, 4096);
  EXPECT_TRUE(m.is_ok()) << m.status().to_string();
  return std::move(m).value();
}

Status add(Metrics& m, const Frame& f) {
  return m.add_frame(f.pd(), f.gd(), f.pl(), f.gl());
}

SectorScan scan(std::vector<std::pair<SectorState, float>> sectors) {
  SectorScan s;
  s.count = static_cast<int>(sectors.size());
  for (std::size_t i = 0; i < sectors.size(); ++i) {
    s.sectors[i].state = sectors[i].first;
    s.sectors[i].range_m = sectors[i].second;
  }
  return s;
}

constexpr auto kFree = SectorState::kFree;
constexpr auto kObstacle = SectorState::kObstacle;
constexpr auto kUnknown = SectorState::kUnknown;

TEST(DepthMetrics, ConstantRatioGivesItsRelativeErrorAndLogRatio) {
  // p = 1.2 g: MRE 0.2, MAE 0.2 * mean(g), RMSE 0.2 * rms(g), RMSElog ln 1.2, all within 1.25.
  const std::vector<float> g = {1.0f, 2.0f, 4.0f, 0.5f};
  std::vector<float> p;
  for (float v : g) p.push_back(1.2f * v);
  Metrics m = make();
  ASSERT_TRUE(add(m, depth_row(p, g)).is_ok());
  const MetricsResult r = m.result();
  EXPECT_EQ(r.depth.pixels, 4u);
  EXPECT_NEAR(r.depth.mre, 0.2, 1e-6);
  EXPECT_NEAR(r.depth.mae, 0.2 * 7.5 / 4, 1e-6);
  EXPECT_NEAR(r.depth.rmse, 0.2 * std::sqrt((1 + 4 + 16 + 0.25) / 4), 1e-6);
  EXPECT_NEAR(r.depth.rmse_log, std::log(1.2), 1e-6);
  EXPECT_EQ(r.depth.delta[0], 1.0);
  EXPECT_EQ(r.depth.delta[2], 1.0);
}

TEST(DepthMetrics, ThresholdsAreSymmetricAndStrict) {
  // Ratios 1.3 (either way round), 1.6, 2 and exactly 1.25: 1.25 is not < 1.25.
  Metrics m = make();
  ASSERT_TRUE(
      add(m, depth_row({1.3f, 1.0f, 1.6f, 2.0f, 1.25f}, {1.0f, 1.3f, 1.0f, 1.0f, 1.0f})).is_ok());
  const MetricsResult r = m.result();
  EXPECT_DOUBLE_EQ(r.depth.delta[0], 0.0);
  EXPECT_DOUBLE_EQ(r.depth.delta[1], 3.0 / 5);  // 1.3, 1.3, 1.25 < 1.5625
  EXPECT_DOUBLE_EQ(r.depth.delta[2], 4.0 / 5);  // and 1.6 < 1.953125; 2 is outside
}

TEST(DepthMetrics, InvalidTruthSkippedPredictionClampedPixelWeighted) {
  Metrics m = make();
  const float inf = std::numeric_limits<float>::infinity();
  // Frame 1: only (p -3 -> 1 mm, g 1) is valid. Frame 2: three exact pixels.
  ASSERT_TRUE(add(m, depth_row({5, 5, 5, 5, -3}, {kNan, 0, -1, inf, 1})).is_ok());
  ASSERT_TRUE(add(m, depth_row({2, 2, 2}, {2, 2, 2})).is_ok());
  const MetricsResult r = m.result();
  EXPECT_EQ(r.frames, 2u);
  EXPECT_EQ(r.depth.pixels, 4u);
  // Pixel-weighted: (1 - 0.001) / 4, not the mean of the per-frame means.
  EXPECT_NEAR(r.depth.mae, 0.999 / 4, 1e-12);
  EXPECT_NEAR(r.depth.mre, 0.999 / 4, 1e-12);
  EXPECT_NEAR(r.depth.rmse_log, std::sqrt(std::log(1e-3) * std::log(1e-3) / 4), 1e-9);
  EXPECT_DOUBLE_EQ(r.depth.delta[0], 0.75);
}

TEST(DepthMetrics, NoValidPixelIsNoValue) {
  Metrics m = make();
  ASSERT_TRUE(add(m, depth_row({1, 1}, {kNan, 0})).is_ok());
  const MetricsResult r = m.result();
  EXPECT_EQ(r.depth.pixels, 0u);
  EXPECT_TRUE(std::isnan(r.depth.mre));
  EXPECT_TRUE(std::isnan(r.depth.delta[0]));
}

TEST(SemanticMetrics, KnownConfusion) {
  // gt   1 1 1 2 2 0 0 9 9 9      class 1: TP 2 FN 1 FP 0 -> IoU 2/3, Acc 2/3
  // pred 1 1 2 2 0 5 9 9 9 200    class 2: TP 1 FP 1 FN 1 -> IoU 1/3, Acc 1/2
  //                               class 9: TP 2 FN 1 (200) -> 2/3; the 9 on '<UNK>' is ignored
  Metrics m = make();
  ASSERT_TRUE(
      add(m, label_row({1, 1, 2, 2, 0, 5, 9, 9, 9, 200}, {1, 1, 1, 2, 2, 0, 0, 9, 9, 9})).is_ok());
  const MetricsResult r = m.result();
  const ConfusionMatrix& cm = m.confusion();
  EXPECT_DOUBLE_EQ(cm.iou(1), 2.0 / 3);
  EXPECT_DOUBLE_EQ(cm.iou(2), 1.0 / 3);
  EXPECT_DOUBLE_EQ(cm.iou(9), 2.0 / 3);
  EXPECT_DOUBLE_EQ(cm.accuracy(2), 0.5);
  EXPECT_TRUE(std::isnan(cm.iou(5)));  // predicted only on an ignored pixel
  EXPECT_EQ(cm.gt_pixels(9), 3u);
  EXPECT_EQ(cm.count(2, 0), 1u);
  EXPECT_EQ(r.semantic.classes_present, 3);
  EXPECT_DOUBLE_EQ(r.semantic.miou, (2.0 / 3 + 1.0 / 3 + 2.0 / 3) / 3);
  EXPECT_DOUBLE_EQ(r.semantic.macc, (2.0 / 3 + 0.5 + 2.0 / 3) / 3);
  EXPECT_DOUBLE_EQ(r.semantic.floor_iou, 2.0 / 3);
}

TEST(SemanticMetrics, AbsentClassIsOutsideTheMeanAndGtBeyondTheClassesIgnored) {
  Metrics m = make();
  // Class 3 predicted on a class-1 pixel but never true; label 20 is not a class.
  ASSERT_TRUE(add(m, label_row({1, 1, 1, 3, 1}, {1, 1, 1, 1, 20})).is_ok());
  const MetricsResult r = m.result();
  EXPECT_EQ(m.confusion().iou(3), 0.0);
  EXPECT_TRUE(std::isnan(m.confusion().accuracy(3)));
  EXPECT_DOUBLE_EQ(r.semantic.miou, 0.75);
  EXPECT_TRUE(std::isnan(r.semantic.floor_iou));
}

TEST(SectorMetrics, RulesMedianOfEvenCountAndMean) {
  Metrics m = make();
  // Frame 1 errors: free 10 vs obstacle 9 -> 1; obstacle 12 capped to 10 vs free -> 0; gt
  // unknown skipped. Frame 2: predicted unknown counts 0 m against 4 -> 4; 2 vs 2.5 -> 0.5.
  ASSERT_TRUE(m.add_sectors(scan({{kFree, 3.0f}, {kObstacle, 12.0f}, {kObstacle, 1.0f}}),
                            scan({{kObstacle, 9.0f}, {kFree, 10.0f}, {kUnknown, 0.0f}}), 10.0)
                  .is_ok());
  ASSERT_TRUE(m.add_sectors(scan({{kUnknown, 7.0f}, {kObstacle, 2.0f}}),
                            scan({{kObstacle, 4.0f}, {kObstacle, 2.5f}}), 10.0)
                  .is_ok());
  const MetricsResult r = m.result();
  EXPECT_EQ(r.sectors.count, 4u);
  EXPECT_DOUBLE_EQ(r.sectors.median_m, 0.75);  // errors 0, 0.5, 1, 4
  EXPECT_DOUBLE_EQ(r.sectors.mean_m, 5.5 / 4);
  // Free 10 vs 9 overruns; the predicted unknown (0 vs 4) is a phantom and the only unknown.
  EXPECT_DOUBLE_EQ(r.sectors.overrun_fraction, 0.25);
  EXPECT_DOUBLE_EQ(r.sectors.phantom_fraction, 0.25);
  EXPECT_DOUBLE_EQ(r.sectors.unknown_fraction, 0.25);
}

TEST(SectorMetrics, OverrunAndPhantomBoundariesAreStrict) {
  Metrics m = make();
  // 2.3f is just below 2 + 0.3 in double, the next float just above; 5.7f is below 5.7, so the
  // free 6 m cap overruns it and not the next float. Exactly half (2 of 4) is no phantom, a
  // float under is; a predicted unknown is one against free, and not over unknown truth.
  const float up23 = std::nextafter(2.3f, 3.0f);
  const float up57 = std::nextafter(5.7f, 6.0f);
  const float below2 = std::nextafter(2.0f, 0.0f);
  ASSERT_TRUE(m.add_sectors(scan({{kObstacle, 2.3f},
                                  {kObstacle, up23},
                                  {kFree, 0.0f},
                                  {kFree, 0.0f},
                                  {kObstacle, 2.0f},
                                  {kObstacle, below2},
                                  {kUnknown, 3.0f},
                                  {kUnknown, 1.0f}}),
                            scan({{kObstacle, 2.0f},
                                  {kObstacle, 2.0f},
                                  {kObstacle, 5.7f},
                                  {kObstacle, up57},
                                  {kObstacle, 4.0f},
                                  {kObstacle, 4.0f},
                                  {kFree, 0.0f},
                                  {kUnknown, 2.0f}}),
                            6.0)
                  .is_ok());
  const MetricsResult r = m.result();
  EXPECT_EQ(r.sectors.count, 7u);
  EXPECT_DOUBLE_EQ(r.sectors.overrun_fraction, 2.0 / 7);
  EXPECT_DOUBLE_EQ(r.sectors.phantom_fraction, 2.0 / 7);
  EXPECT_DOUBLE_EQ(r.sectors.unknown_fraction, 1.0 / 7);
  EXPECT_EQ(kSectorOverrunMarginM, 0.3);
  EXPECT_EQ(kSectorPhantomRatio, 0.5);
}

TEST(SectorMetrics, MedianOfOddCountAndNoSectors) {
  Metrics m = make();
  EXPECT_TRUE(std::isnan(m.result().sectors.median_m));
  EXPECT_TRUE(std::isnan(m.result().sectors.overrun_fraction));
  EXPECT_TRUE(std::isnan(m.result().sectors.phantom_fraction));
  EXPECT_TRUE(std::isnan(m.result().sectors.unknown_fraction));
  ASSERT_TRUE(m.add_sectors(scan({{kObstacle, 1.0f}, {kObstacle, 5.0f}, {kObstacle, 2.0f}}),
                            scan({{kObstacle, 1.5f}, {kObstacle, 1.0f}, {kObstacle, 4.0f}}), 10.0)
                  .is_ok());
  EXPECT_DOUBLE_EQ(m.result().sectors.median_m, 2.0);  // errors 0.5, 4, 2
}

TEST(Metrics, RefusesMismatchesAndCountsNothingThen) {
  Metrics m = make(2);
  const Frame f = depth_row({1, 2}, {1, 2});
  const std::vector<std::uint8_t> three_labels = {9, 9, 9};
  const vision::LabelView wide{three_labels.data(), 3, 1, 3};
  EXPECT_EQ(m.add_frame(f.pd(), f.gd(), f.pl(), wide).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(m.result().frames, 0u);
  EXPECT_EQ(m.result().depth.pixels, 0u);
  EXPECT_EQ(m.add_sectors(scan({{kFree, 1}}), scan({{kFree, 1}, {kFree, 1}}), 10.0).code(),
            StatusCode::kInvalidArgument);
  // Three known sectors do not fit the room for two; none is stored.
  const SectorScan three = scan({{kFree, 1}, {kFree, 1}, {kFree, 1}});
  EXPECT_EQ(m.add_sectors(three, three, 10.0).code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(m.result().sectors.count, 0u);
  EXPECT_EQ(m.add_sectors(three, three, 0.0).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(Metrics::create(1, 0, 0, 0).is_ok());
  EXPECT_FALSE(Metrics::create(kClasses, 0, 0, 0).is_ok());
  EXPECT_FALSE(Metrics::create(kClasses, kClasses, 0, 0).is_ok());
  EXPECT_FALSE(Metrics::create(257, 9, 0, 0).is_ok());
}

TEST(Metrics, AddingFramesAndResultAllocateNothing) {
  Metrics m = make(8);
  const Frame f = depth_row({1, 2, 3, -1}, {1.5f, 2, kNan, 4});
  const SectorScan pred = scan({{kFree, 1}, {kObstacle, 2}, {kUnknown, 0}, {kObstacle, 3}});
  const SectorScan truth = scan({{kObstacle, 4}, {kObstacle, 1}, {kFree, 10}, {kUnknown, 0}});
  const auto before = testing::allocation_count();
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(add(m, f).is_ok());
    ASSERT_TRUE(m.add_sectors(pred, truth, 10.0).is_ok());
  }
  const MetricsResult r = m.result();
  EXPECT_EQ(testing::allocation_count(), before);
  EXPECT_EQ(r.frames, 2u);
  EXPECT_EQ(r.sectors.count, 6u);
}

// Monocular depth is judged after scaling each frame to the truth's median: a prediction twice
// the truth everywhere is all wrong unscaled and exact scaled; the scale is per frame.
TEST(Metrics, MedianScalingTakesEachFramesOwnScale) {
  Metrics m = make();
  const Frame twice = depth_row({2.0f, 4.0f, 6.0f, 8.0f}, {1.0f, 2.0f, 3.0f, 4.0f});
  const Frame half = depth_row({0.5f, 1.0f, 1.5f, 2.0f}, {1.0f, 2.0f, 3.0f, 4.0f});
  ASSERT_TRUE(add(m, twice).is_ok());
  ASSERT_TRUE(add(m, half).is_ok());
  const MetricsResult r = m.result();
  EXPECT_EQ(r.depth.delta[0], 0.0);
  EXPECT_EQ(r.depth_median_scaled.pixels, 8u);
  EXPECT_EQ(r.depth_median_scaled.delta[0], 1.0);
  EXPECT_NEAR(r.depth_median_scaled.mre, 0.0, 1e-12);
}

TEST(Metrics, TheMedianScaleOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  // Truth 1, 2, 3, 10 (median 2.5); prediction 1, 1, 1, 1 (median 1); one invalid pixel.
  const std::vector<float> gt = {1.0f, 2.0f, kNan, 3.0f, 10.0f};
  const std::vector<float> pred = {1.0f, 1.0f, 50.0f, 1.0f, 1.0f};
  std::vector<double> scratch(10);
  const double s = median_scale({pred.data(), 5, 1, 5}, {gt.data(), 5, 1, 5}, scratch);
  EXPECT_DOUBLE_EQ(s, 2.5);
  std::vector<double> small(4);  // under 2 x pixels: refused, not overrun
  EXPECT_TRUE(std::isnan(median_scale({pred.data(), 5, 1, 5}, {gt.data(), 5, 1, 5}, small)));
}

TEST(Metrics, AFrameLargerThanTheMetricsWereMadeForIsRefused) {
  auto m = Metrics::create(kClasses, kFloor, 8, 2);
  ASSERT_TRUE(m.is_ok());
  const Frame f = label_row({9, 9, 9}, {9, 9, 9});
  const Status st = add(*m, f);
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("larger"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace panonav::eval
