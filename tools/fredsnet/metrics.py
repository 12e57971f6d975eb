# SPDX-License-Identifier: Apache-2.0
"""Accuracy metrics of depth, semantics and free-space sectors (docs/EVAL.md).

The definitions are the ones `panonav eval` implements in C++ (src/eval/); the two are checked
against each other through tests/fixtures/eval/. Everything is accumulated in float64 over all
valid pixels (or sectors) of all frames, so a frame weighs by its pixel count, not as one mean.
"""

import json
import os
from typing import Dict, List, Optional

import numpy as np

MIN_PRED_DEPTH_M = 1e-3  # predictions are clamped here before ratios and logarithms
DELTA_BASE = 1.25
# A compared sector is an overrun when r_pred > r_gt + OVERRUN_MARGIN_M (reported farther than
# the truth: the unsafe error) and a phantom when r_pred < PHANTOM_RATIO * r_gt (blocked at under
# half its true range), both strict and in float64, with the same expressions as
# src/eval/sector_errors.hpp so that a range near a boundary falls on the same side in both.
OVERRUN_MARGIN_M = 0.3
PHANTOM_RATIO = 0.5

# Sector states as SectorState in include/panonav/sectors.hpp.
UNKNOWN, FREE, OBSTACLE = 0, 1, 2
STATE_NAMES = {"unknown": UNKNOWN, "free": FREE, "obstacle": OBSTACLE}

DEPTH_UNITS_PER_METRE = 512.0  # docs/SCENEGEN.md: Stanford2D3DS encoding
DEPTH_INVALID = 65535


def sector_ranges(states, ranges, max_range: float, unknown_value: float) -> np.ndarray:
    """Per-sector ranges in metres as the sector error compares them.

    Free counts as max_range, an obstacle as its range capped at max_range, unknown as
    `unknown_value` (0.0 for predictions: the robot must treat it as blocked; NaN for ground
    truth: the sector is skipped).
    """
    states = np.asarray(states)
    r = np.minimum(np.asarray(ranges, dtype=np.float64), float(max_range))
    out = np.where(states == FREE, float(max_range), r)
    return np.where(states == UNKNOWN, float(unknown_value), out)


class Metrics:
    """Depth, semantic and sector metrics accumulated over frames.

    num_classes counts class 0 ('<UNK>'), whose ground-truth pixels are ignored; floor_class is
    the index reported as floor_iou.
    """

    def __init__(self, num_classes: int, floor_class: int):
        if num_classes < 2:
            raise ValueError(f"num_classes must be at least 2, got {num_classes}")
        if not 1 <= floor_class < num_classes:
            raise ValueError(f"floor_class {floor_class} is not in 1..{num_classes - 1}")
        self.num_classes = num_classes
        self.floor_class = floor_class
        self.frames = 0
        self.depth_pixels = 0
        self.sum_rel = 0.0
        self.sum_abs = 0.0
        self.sum_sq = 0.0
        self.sum_sq_log = 0.0
        self.delta_count = [0, 0, 0]
        # The same sums after each frame's prediction is scaled to the ground truth's median.
        self.scaled_pixels = 0
        self.scaled_sum_rel = 0.0
        self.scaled_delta_count = [0, 0, 0]
        # confusion[g, p]: pixels of ground-truth class g predicted as p (p < num_classes);
        # gt_total[g] also counts predictions outside 0..num_classes-1 (misses of g).
        self.confusion = np.zeros((num_classes, num_classes), dtype=np.int64)
        self.gt_total = np.zeros(num_classes, dtype=np.int64)
        self.sector_errors: List[np.ndarray] = []
        self.sector_overruns = 0
        self.sector_phantoms = 0
        self.sector_unknowns = 0

    def add_frame(self, pred_depth, gt_depth, pred_labels, gt_labels,
                  pred_sectors=None, gt_sectors=None, pred_unknown=None) -> None:
        """Adds one frame.

        pred_depth, gt_depth: H x W metres; ground truth NaN, infinite or <= 0 is invalid.
        pred_labels, gt_labels: H x W class ids. pred_sectors, gt_sectors: 1-D per-sector ranges
        in metres as sector_ranges() gives them (ground truth NaN = unknown, skipped).
        pred_unknown: with sectors, 1-D bool, the predicted sectors whose state is unknown
        (sector_ranges() made them 0 m, which an obstacle at 0 m would also be).
        """
        pred_depth = np.asarray(pred_depth)
        gt_depth = np.asarray(gt_depth)
        pred_labels = np.asarray(pred_labels)
        gt_labels = np.asarray(gt_labels)
        if pred_depth.shape != gt_depth.shape or pred_labels.shape != gt_labels.shape:
            raise ValueError(f"shapes differ: depth {pred_depth.shape} vs {gt_depth.shape}, "
                             f"labels {pred_labels.shape} vs {gt_labels.shape}")
        self._add_depth(pred_depth.astype(np.float64), gt_depth.astype(np.float64))
        self._add_labels(pred_labels.astype(np.int64), gt_labels.astype(np.int64))
        if len({pred_sectors is None, gt_sectors is None, pred_unknown is None}) > 1:
            raise ValueError("pred_sectors, gt_sectors and pred_unknown must be given together")
        if pred_sectors is not None:
            self._add_sectors(np.asarray(pred_sectors, dtype=np.float64),
                              np.asarray(gt_sectors, dtype=np.float64),
                              np.asarray(pred_unknown, dtype=bool))
        self.frames += 1

    def _add_depth(self, pred: np.ndarray, gt: np.ndarray) -> None:
        with np.errstate(invalid="ignore"):
            valid = np.isfinite(gt) & (gt > 0)
        g = gt[valid]
        p = np.maximum(pred[valid], MIN_PRED_DEPTH_M)
        diff = p - g
        self.depth_pixels += int(g.size)
        self.sum_rel += float(np.sum(np.abs(diff) / g))
        self.sum_abs += float(np.sum(np.abs(diff)))
        self.sum_sq += float(np.sum(diff * diff))
        log_diff = np.log(p) - np.log(g)
        self.sum_sq_log += float(np.sum(log_diff * log_diff))
        ratio = np.maximum(p / g, g / p)
        for k in range(3):
            self.delta_count[k] += int(np.count_nonzero(ratio < DELTA_BASE ** (k + 1)))
        if g.size == 0:
            return
        # Median scaling: median(truth) / median(clamped prediction) over the valid pixels
        # (np.median of an even count is the mean of the middle two, as in C++), applied to the
        # prediction before it is clamped again.
        scale = float(np.median(g)) / float(np.median(p))
        ps = np.maximum(scale * pred[valid], MIN_PRED_DEPTH_M)
        self.scaled_pixels += int(g.size)
        self.scaled_sum_rel += float(np.sum(np.abs(ps - g) / g))
        ratio = np.maximum(ps / g, g / ps)
        for k in range(3):
            self.scaled_delta_count[k] += int(np.count_nonzero(ratio < DELTA_BASE ** (k + 1)))

    def _add_labels(self, pred: np.ndarray, gt: np.ndarray) -> None:
        c = self.num_classes
        counted = (gt >= 1) & (gt < c)
        g = gt[counted]
        p = pred[counted]
        self.gt_total += np.bincount(g, minlength=c)
        inside = p < c
        flat = g[inside] * c + p[inside]
        self.confusion += np.bincount(flat, minlength=c * c).reshape(c, c)

    def _add_sectors(self, pred: np.ndarray, gt: np.ndarray, unknown: np.ndarray) -> None:
        if pred.shape != gt.shape or pred.ndim != 1 or unknown.shape != pred.shape:
            raise ValueError(f"sector arrays must be 1-D and alike: {pred.shape} vs {gt.shape} "
                             f"vs {unknown.shape}")
        known = ~np.isnan(gt)
        p = pred[known]
        g = gt[known]
        self.sector_errors.append(np.abs(p - g))
        self.sector_overruns += int(np.count_nonzero(p > g + OVERRUN_MARGIN_M))
        self.sector_phantoms += int(np.count_nonzero(p < PHANTOM_RATIO * g))
        self.sector_unknowns += int(np.count_nonzero(unknown[known]))

    def class_iou(self) -> List[Optional[float]]:
        """IoU per class (index 0 included, always None); None where TP + FP + FN is 0."""
        out: List[Optional[float]] = [None]
        for k in range(1, self.num_classes):
            tp = int(self.confusion[k, k])
            fp = int(self.confusion[1:, k].sum()) - tp
            fn = int(self.gt_total[k]) - tp
            out.append(tp / (tp + fp + fn) if tp + fp + fn > 0 else None)
        return out

    def class_acc(self) -> List[Optional[float]]:
        """TP / (TP + FN) per class; None where the class has no ground-truth pixel."""
        out: List[Optional[float]] = [None]
        for k in range(1, self.num_classes):
            n = int(self.gt_total[k])
            out.append(int(self.confusion[k, k]) / n if n > 0 else None)
        return out

    def result(self) -> Dict[str, object]:
        """The metrics as docs/EVAL.md names them; None where a metric has no data."""
        n = self.depth_pixels

        def mean(s: float) -> Optional[float]:
            return s / n if n > 0 else None

        iou = self.class_iou()
        acc = self.class_acc()
        present = [k for k in range(1, self.num_classes) if self.gt_total[k] > 0]
        errors = (np.concatenate(self.sector_errors) if self.sector_errors
                  else np.zeros(0, dtype=np.float64))

        ns = self.scaled_pixels

        def sector_fraction(count: int) -> Optional[float]:
            return count / errors.size if errors.size else None

        return {
            "frames": self.frames,
            "depth_pixels": n,
            "mre": mean(self.sum_rel),
            "mae": mean(self.sum_abs),
            "rmse": float(np.sqrt(self.sum_sq / n)) if n > 0 else None,
            "rmse_log": float(np.sqrt(self.sum_sq_log / n)) if n > 0 else None,
            "delta1": self.delta_count[0] / n if n > 0 else None,
            "delta2": self.delta_count[1] / n if n > 0 else None,
            "delta3": self.delta_count[2] / n if n > 0 else None,
            "mre_median_scaled": self.scaled_sum_rel / ns if ns > 0 else None,
            "delta1_median_scaled": self.scaled_delta_count[0] / ns if ns > 0 else None,
            "delta2_median_scaled": self.scaled_delta_count[1] / ns if ns > 0 else None,
            "delta3_median_scaled": self.scaled_delta_count[2] / ns if ns > 0 else None,
            "miou": float(np.mean([iou[k] for k in present])) if present else None,
            "macc": float(np.mean([acc[k] for k in present])) if present else None,
            "floor_iou": iou[self.floor_class],
            "classes_present": len(present),
            "class_iou": iou,
            "class_acc": acc,
            "sector_count": int(errors.size),
            "sector_err_median_m": float(np.median(errors)) if errors.size else None,
            "sector_err_mean_m": float(np.mean(errors)) if errors.size else None,
            "sector_overrun_fraction": sector_fraction(self.sector_overruns),
            "sector_phantom_fraction": sector_fraction(self.sector_phantoms),
            "sector_unknown_fraction": sector_fraction(self.sector_unknowns),
        }


def load_scene(directory: str, index: int) -> Dict[str, object]:
    """One scene of a panonav-scenegen folder (docs/SCENEGEN.md).

    Returns rgb (H x W x 3 uint8), depth (H x W float64 metres, NaN where invalid), labels
    (H x W uint8), meta (the parsed JSON) and gt_sectors (per-sector ranges as sector_ranges()
    gives them for ground truth).
    """
    from PIL import Image  # only the scene loader needs PIL

    stem = os.path.join(directory, f"{index:06d}")
    with Image.open(stem + "_rgb.png") as im:
        rgb = np.array(im.convert("RGB"), dtype=np.uint8)
    with Image.open(stem + "_depth.png") as im:
        if im.mode not in ("I;16", "I"):
            raise ValueError(f"{stem}_depth.png: expected a 16-bit grey PNG, got mode {im.mode}")
        units = np.array(im, dtype=np.int64)
    with Image.open(stem + "_labels.png") as im:
        if im.mode != "L":
            raise ValueError(f"{stem}_labels.png: expected an 8-bit grey PNG, got mode {im.mode}")
        labels = np.array(im, dtype=np.uint8)
    with open(stem + ".json", encoding="utf-8") as f:
        meta = json.load(f)
    depth = np.where(units == DEPTH_INVALID, np.nan, units / DEPTH_UNITS_PER_METRE)
    sec = meta["sectors"]
    states = np.array([STATE_NAMES[s] for s in sec["state"]], dtype=np.int64)
    gt = sector_ranges(states, sec["range_m"], sec["max_range"], np.nan)
    return {"rgb": rgb, "depth": depth, "labels": labels, "meta": meta, "gt_sectors": gt}
