// SPDX-License-Identifier: Apache-2.0
// The accuracy of a dataset run: depth errors, the semantic confusion matrix and sector errors,
// accumulated frame by frame with memory reserved once at create() (docs/EVAL.md has every
// definition; tools/fredsnet/metrics.py implements the same ones in Python).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "eval/confusion_matrix.hpp"
#include "eval/depth_errors.hpp"
#include "eval/sector_errors.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::eval {

struct MetricsResult {
  std::uint64_t frames = 0;
  DepthMetrics depth;
  // The same after each frame's prediction is scaled to the ground truth's median (the
  // monocular-depth convention: scale-free accuracy, what real datasets report).
  DepthMetrics depth_median_scaled;
  SemanticMetrics semantic;
  SectorMetrics sectors;
};

class Metrics {
 public:
  // num_classes counts class 0; floor_class (1..C-1) is reported as floor_iou; room for
  // `sector_capacity` sector errors (frames x sectors) and frames of up to `frame_pixels` pixels
  // for the median scaling. The only place that allocates.
  static Result<Metrics> create(int num_classes, int floor_class, std::size_t sector_capacity,
                                std::size_t frame_pixels);

  // One frame's maps, all the same size (checked before anything is counted). Counts a frame.
  // Allocates nothing.
  Status add_frame(vision::DepthView pred_depth, vision::DepthView gt_depth,
                   vision::LabelView pred_labels, vision::LabelView gt_labels);
  // The same frame's sectors (see SectorErrors::add). Allocates nothing.
  Status add_sectors(const SectorScan& pred, const SectorScan& truth, double max_range_m);

  const ConfusionMatrix& confusion() const { return confusion_; }
  // Reorders the stored sector errors (for the median); allocates nothing.
  MetricsResult result();

 private:
  int floor_class_ = 0;
  std::uint64_t frames_ = 0;
  DepthErrors depth_;
  DepthErrors depth_scaled_;
  std::vector<double> scratch_;  // 2 x frame_pixels, for median_scale
  ConfusionMatrix confusion_;
  SectorErrors sectors_;
};

}  // namespace panonav::eval
