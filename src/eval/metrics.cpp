// SPDX-License-Identifier: Apache-2.0
#include "eval/metrics.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace panonav::eval {
namespace {

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

}  // namespace

Result<Metrics> Metrics::create(int num_classes, int floor_class, std::size_t sector_capacity,
                                std::size_t frame_pixels) {
  PANONAV_ASSIGN_OR_RETURN(ConfusionMatrix confusion, ConfusionMatrix::create(num_classes));
  if (floor_class < 1 || floor_class >= num_classes) {
    return invalid_argument("floor class " + std::to_string(floor_class) + " is not in 1.." +
                            std::to_string(num_classes - 1));
  }
  PANONAV_ASSIGN_OR_RETURN(SectorErrors sectors, SectorErrors::create(sector_capacity));
  Metrics m;
  m.floor_class_ = floor_class;
  m.confusion_ = std::move(confusion);
  m.sectors_ = std::move(sectors);
  m.scratch_.assign(2 * frame_pixels, 0.0);
  return m;
}

Status Metrics::add_frame(vision::DepthView pred_depth, vision::DepthView gt_depth,
                          vision::LabelView pred_labels, vision::LabelView gt_labels) {
  const int w = gt_depth.width;
  const int h = gt_depth.height;
  if (pred_depth.width != w || pred_depth.height != h || pred_labels.width != w ||
      pred_labels.height != h || gt_labels.width != w || gt_labels.height != h) {
    return invalid_argument(
        "frame maps differ in size: depth " + size_text(pred_depth.width, pred_depth.height) +
        " vs " + size_text(w, h) + ", labels " + size_text(pred_labels.width, pred_labels.height) +
        " vs " + size_text(gt_labels.width, gt_labels.height));
  }
  if (static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 2 > scratch_.size()) {
    return invalid_argument("frame of " + size_text(w, h) + " pixels is larger than the " +
                            std::to_string(scratch_.size() / 2) + " Metrics was created for");
  }
  PANONAV_RETURN_IF_ERROR(depth_.add(pred_depth, gt_depth));
  const double scale = median_scale(pred_depth, gt_depth, scratch_);
  // Without valid pixels there is nothing to count either way.
  if (std::isfinite(scale)) PANONAV_RETURN_IF_ERROR(depth_scaled_.add(pred_depth, gt_depth, scale));
  PANONAV_RETURN_IF_ERROR(confusion_.add(pred_labels, gt_labels));
  ++frames_;
  return Status::ok();
}

Status Metrics::add_sectors(const SectorScan& pred, const SectorScan& truth, double max_range_m) {
  return sectors_.add(pred, truth, max_range_m);
}

MetricsResult Metrics::result() {
  MetricsResult r;
  r.frames = frames_;
  r.depth = depth_.result();
  r.depth_median_scaled = depth_scaled_.result();
  r.semantic = confusion_.result(floor_class_);
  r.sectors = sectors_.result();
  return r;
}

}  // namespace panonav::eval
