// SPDX-License-Identifier: Apache-2.0
// Semantic accuracy as a confusion matrix over every pixel whose ground-truth class is in
// 1..C-1 (class 0, '<UNK>', is not ground truth). Predictions of any value count, 0 included;
// one outside 0..C-1 is a miss of the true class and a false positive of none (docs/EVAL.md).
#pragma once

#include <cstdint>
#include <vector>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::eval {

struct SemanticMetrics {
  int classes_present = 0;  // classes >= 1 with ground-truth pixels, the ones averaged
  // NaN when classes_present == 0.
  double miou = 0, macc = 0;
  double floor_iou = 0;  // NaN when the floor class has no TP + FP + FN at all
};

class ConfusionMatrix {
 public:
  // num_classes: 2..256 (labels are bytes). Allocates the C x C counts here, once.
  static Result<ConfusionMatrix> create(int num_classes);

  // Both label maps the same size. Allocates nothing.
  Status add(vision::LabelView pred, vision::LabelView gt);

  int num_classes() const { return classes_; }
  // Pixels of true class `gt` predicted as `pred` (both < num_classes).
  std::uint64_t count(int gt, int pred) const;
  // Ground-truth pixels of class c, whatever was predicted.
  std::uint64_t gt_pixels(int c) const;
  // TP / (TP + FP + FN) and TP / (TP + FN) of class c >= 1; NaN when the denominator is 0.
  double iou(int c) const;
  double accuracy(int c) const;

  SemanticMetrics result(int floor_class) const;

 private:
  int classes_ = 0;
  std::vector<std::uint64_t> counts_;    // [gt * C + pred]
  std::vector<std::uint64_t> gt_total_;  // [gt], predictions >= C included
};

}  // namespace panonav::eval
