# SPDX-License-Identifier: Apache-2.0
"""Writes tests/fixtures/eval/: synthetic frames and the Python metrics' golden results.

Each frame i has frameI_{pred,gt}_depth.npy (float32 metres), frameI_{pred,gt}_labels.npy
(uint8) and frameI_{pred,gt}_sector_{state,range}.npy (uint8 SectorState values, float32
metres). The frames differ in size and include every edge case of docs/EVAL.md: invalid ground
truth (NaN, 0, negative, infinite), predictions <= 0 (clamped to 1 mm), '<UNK>' and out-of-range
ground-truth labels (ignored), predicted labels 0 and >= num_classes (misses), a class that
never occurs in the ground truth, unknown sectors on either side and obstacles beyond the cap,
and frame 0 starts with hand-placed sectors on either side of the overrun and phantom
boundaries (BOUNDARY_SECTORS). golden.json holds tools/fredsnet/metrics.py's result;
tests/eval/metrics_golden_test.cpp checks the C++ accumulator against it.

    /usr/bin/python3 tools/make_eval_fixture.py [--out tests/fixtures/eval]
"""

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fredsnet import metrics  # noqa: E402

NUM_CLASSES = 14
FLOOR_CLASS = 9
ABSENT_CLASS = 3  # never in the ground truth, sometimes predicted
MAX_RANGE_M = 6.0
SECTORS = 12
SIZES = ((12, 24), (8, 16), (12, 24))  # (H, W) per frame


def _f32(x: float) -> float:
    return float(np.float32(x))


def _above(x: float) -> float:
    return float(np.nextafter(np.float32(x), np.float32(np.inf)))


def _below(x: float) -> float:
    return float(np.nextafter(np.float32(x), np.float32(-np.inf)))


# (pred state, pred range, gt state, gt range) for frame 0's first sectors, against the 6 m cap:
# each boundary straddled by one float32 step, since the float ranges cannot lie exactly on
# r_gt + 0.3 (0.3 is not a binary fraction).
_F, _O, _U = metrics.FREE, metrics.OBSTACLE, metrics.UNKNOWN
BOUNDARY_SECTORS = (
    (_O, _f32(2.3), _O, 2.0),    # float32(2.3) < 2 + 0.3 in float64: not an overrun
    (_O, _above(2.3), _O, 2.0),  # one step more: an overrun
    (_F, 0.0, _O, _f32(5.7)),    # 6 > float32(5.7) + 0.3 (it is below 5.7): an overrun
    (_F, 0.0, _O, _above(5.7)),  # 6 < that + 0.3: not an overrun
    (_O, 2.0, _O, 4.0),          # exactly half: not a phantom (strict)
    (_O, _below(2.0), _O, 4.0),  # just under half: a phantom
    (_U, 3.0, _F, 0.0),          # predicted unknown (0 m) against free: phantom and unknown
    (_U, 1.0, _U, 2.0),          # unknown truth: skipped, not counted as a predicted unknown
    (_O, 9.0, _F, 0.0),          # an obstacle beyond the cap against free: neither
    (_O, 5.0, _O, 1.0),          # far beyond the truth: an overrun
)


def make_frame(rng: np.random.Generator, h: int, w: int, first: bool):
    gt_depth = rng.uniform(0.3, 9.0, (h, w))
    pred_depth = gt_depth * np.exp(rng.normal(0.0, 0.2, (h, w)))
    flat = gt_depth.reshape(-1)
    holes = rng.choice(flat.size, size=flat.size // 8, replace=False)
    flat[holes[0::4]] = np.nan
    flat[holes[1::4]] = 0.0
    flat[holes[2::4]] = -1.0
    flat[holes[3::4]] = np.inf
    pred_flat = pred_depth.reshape(-1)
    bad = rng.choice(flat.size, size=4, replace=False)
    pred_flat[bad[:2]] = 0.0
    pred_flat[bad[2:]] = -0.5

    gt_labels = rng.integers(0, NUM_CLASSES, (h, w))
    gt_labels[gt_labels == ABSENT_CLASS] = FLOOR_CLASS
    gt_labels.reshape(-1)[rng.choice(h * w, size=3, replace=False)] = 20  # not a class: ignored
    keep = rng.random((h, w)) < 0.7
    pred_labels = np.where(keep, gt_labels, rng.integers(0, NUM_CLASSES + 3, (h, w)))
    pred_labels = np.where(pred_labels == 20, 255, pred_labels)

    states = (metrics.UNKNOWN, metrics.FREE, metrics.OBSTACLE)
    gt_state = rng.choice(states, size=SECTORS, p=(0.15, 0.35, 0.5))
    pred_state = rng.choice(states, size=SECTORS, p=(0.2, 0.3, 0.5))
    gt_range = rng.uniform(0.2, 8.0, SECTORS)
    pred_range = rng.uniform(0.2, 8.0, SECTORS)
    if first:
        for i, (ps, pr, gs, gr) in enumerate(BOUNDARY_SECTORS):
            pred_state[i], pred_range[i], gt_state[i], gt_range[i] = ps, pr, gs, gr
    return {
        "pred_depth": pred_depth.astype(np.float32),
        "gt_depth": gt_depth.astype(np.float32),
        "pred_labels": pred_labels.astype(np.uint8),
        "gt_labels": gt_labels.astype(np.uint8),
        "pred_sector_state": pred_state.astype(np.uint8),
        "pred_sector_range": pred_range.astype(np.float32),
        "gt_sector_state": gt_state.astype(np.uint8),
        "gt_sector_range": gt_range.astype(np.float32),
    }


def golden(frames) -> dict:
    m = metrics.Metrics(NUM_CLASSES, FLOOR_CLASS)
    for f in frames:
        pred = metrics.sector_ranges(f["pred_sector_state"], f["pred_sector_range"], MAX_RANGE_M,
                                     0.0)
        gt = metrics.sector_ranges(f["gt_sector_state"], f["gt_sector_range"], MAX_RANGE_M,
                                   np.nan)
        m.add_frame(f["pred_depth"], f["gt_depth"], f["pred_labels"], f["gt_labels"], pred, gt,
                    f["pred_sector_state"] == metrics.UNKNOWN)
    return m.result()


def main() -> int:
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=os.path.join(repo, "tests", "fixtures", "eval"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rng = np.random.default_rng(20261214)
    frames = [make_frame(rng, h, w, i == 0) for i, (h, w) in enumerate(SIZES)]
    # An even number of compared sectors, so the median is the mean of the middle two (the case
    # that is easiest to get wrong).
    known = sum(int(np.count_nonzero(f["gt_sector_state"] != metrics.UNKNOWN)) for f in frames)
    if known % 2 == 1:
        last = frames[-1]["gt_sector_state"]
        last[np.flatnonzero(last != metrics.UNKNOWN)[0]] = metrics.UNKNOWN
    for i, f in enumerate(frames):
        for name, array in f.items():
            np.save(os.path.join(args.out, f"frame{i}_{name}.npy"), array)
    doc = {
        "num_classes": NUM_CLASSES,
        "floor_class": FLOOR_CLASS,
        "max_range_m": MAX_RANGE_M,
        "frames": len(frames),
        "metrics": golden(frames),
    }
    with open(os.path.join(args.out, "golden.json"), "w", encoding="utf-8") as fp:
        json.dump(doc, fp, indent=1, allow_nan=False)
        fp.write("\n")
    print(f"wrote {len(frames)} frames and golden.json to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
