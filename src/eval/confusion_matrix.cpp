// SPDX-License-Identifier: Apache-2.0
#include "eval/confusion_matrix.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace panonav::eval {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Result<ConfusionMatrix> ConfusionMatrix::create(int num_classes) {
  if (num_classes < 2 || num_classes > 256) {
    return invalid_argument("number of classes must be 2..256, got " + std::to_string(num_classes));
  }
  ConfusionMatrix m;
  m.classes_ = num_classes;
  const auto c = static_cast<std::size_t>(num_classes);
  m.counts_.assign(c * c, 0);
  m.gt_total_.assign(c, 0);
  return m;
}

Status ConfusionMatrix::add(vision::LabelView pred, vision::LabelView gt) {
  if (pred.width != gt.width || pred.height != gt.height) {
    return invalid_argument("label maps differ in size: prediction " + std::to_string(pred.width) +
                            "x" + std::to_string(pred.height) + ", ground truth " +
                            std::to_string(gt.width) + "x" + std::to_string(gt.height));
  }
  const auto c = static_cast<std::size_t>(classes_);
  for (int y = 0; y < gt.height; ++y) {
    const std::uint8_t* prow = pred.row(y);
    const std::uint8_t* grow = gt.row(y);
    for (int x = 0; x < gt.width; ++x) {
      const std::size_t g = grow[x];
      if (g == 0 || g >= c) continue;
      ++gt_total_[g];
      const std::size_t p = prow[x];
      if (p < c) ++counts_[g * c + p];
    }
  }
  return Status::ok();
}

std::uint64_t ConfusionMatrix::count(int gt, int pred) const {
  return counts_[static_cast<std::size_t>(gt) * static_cast<std::size_t>(classes_) +
                 static_cast<std::size_t>(pred)];
}

std::uint64_t ConfusionMatrix::gt_pixels(int c) const {
  return gt_total_[static_cast<std::size_t>(c)];
}

double ConfusionMatrix::iou(int c) const {
  const std::uint64_t tp = count(c, c);
  std::uint64_t predicted = 0;  // TP + FP: every counted pixel predicted as c
  for (int g = 1; g < classes_; ++g) predicted += count(g, c);
  const std::uint64_t fn = gt_pixels(c) - tp;
  const std::uint64_t denominator = predicted + fn;
  return denominator == 0 ? kNan : static_cast<double>(tp) / static_cast<double>(denominator);
}

double ConfusionMatrix::accuracy(int c) const {
  const std::uint64_t n = gt_pixels(c);
  return n == 0 ? kNan : static_cast<double>(count(c, c)) / static_cast<double>(n);
}

SemanticMetrics ConfusionMatrix::result(int floor_class) const {
  SemanticMetrics m;
  double sum_iou = 0, sum_acc = 0;
  for (int c = 1; c < classes_; ++c) {
    if (gt_pixels(c) == 0) continue;
    ++m.classes_present;
    sum_iou += iou(c);
    sum_acc += accuracy(c);
  }
  m.miou = m.classes_present == 0 ? kNan : sum_iou / m.classes_present;
  m.macc = m.classes_present == 0 ? kNan : sum_acc / m.classes_present;
  m.floor_iou = floor_class >= 1 && floor_class < classes_ ? iou(floor_class) : kNan;
  return m;
}

}  // namespace panonav::eval
