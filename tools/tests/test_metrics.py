# SPDX-License-Identifier: Apache-2.0
"""tools/fredsnet/metrics.py against cases worked out by hand."""

import json
import math
import os
import tempfile
import unittest

import numpy as np
from PIL import Image

from fredsnet import metrics
from fredsnet.metrics import FREE, OBSTACLE, UNKNOWN, Metrics
from tests import helpers

C = 14
FLOOR = 9


def flat_labels(h, w, value=FLOOR):
    return np.full((h, w), value, dtype=np.uint8)


class DepthMetricsTest(unittest.TestCase):
    def one_frame(self, pred, gt):
        m = Metrics(C, FLOOR)
        pred = np.asarray(pred, dtype=np.float32)
        gt = np.asarray(gt, dtype=np.float32)
        m.add_frame(pred, gt, flat_labels(*gt.shape), flat_labels(*gt.shape))
        return m.result()

    def test_constant_ratio(self):
        g = np.array([[1.0, 2.0], [4.0, 0.5]])
        r = self.one_frame(1.1 * g, g)
        self.assertAlmostEqual(r["mre"], 0.1, places=6)
        self.assertAlmostEqual(r["mae"], 0.1 * g.mean(), places=6)
        self.assertAlmostEqual(r["rmse"], 0.1 * math.sqrt((g * g).mean()), places=6)
        self.assertAlmostEqual(r["rmse_log"], math.log(1.1), places=6)
        self.assertEqual((r["delta1"], r["delta2"], r["delta3"]), (1.0, 1.0, 1.0))
        self.assertEqual(r["depth_pixels"], 4)

    def test_under_estimate_counts_like_over_estimate(self):
        # p = g / 1.3 gives max(p/g, g/p) = 1.3: outside 1.25, inside 1.25^2.
        g = np.full((2, 3), 3.0)
        r = self.one_frame(g / 1.3, g)
        self.assertEqual((r["delta1"], r["delta2"], r["delta3"]), (0.0, 1.0, 1.0))
        self.assertAlmostEqual(r["rmse_log"], math.log(1.3), places=6)
        self.assertAlmostEqual(r["mre"], 1.0 - 1.0 / 1.3, places=6)

    def test_half_exact_half_double(self):
        g = np.full((2, 2), 2.0)
        p = np.array([[2.0, 4.0], [2.0, 4.0]])
        r = self.one_frame(p, g)
        self.assertEqual(r["mre"], 0.5)
        self.assertEqual(r["mae"], 1.0)
        self.assertEqual(r["rmse"], math.sqrt(2.0))
        self.assertAlmostEqual(r["rmse_log"], math.log(2.0) / math.sqrt(2.0), places=12)
        # 2 > 1.25^3 = 1.953125, so the doubled pixels fail every threshold.
        self.assertEqual((r["delta1"], r["delta2"], r["delta3"]), (0.5, 0.5, 0.5))

    def test_invalid_ground_truth_is_skipped_and_predictions_are_clamped(self):
        g = np.array([[np.nan, 0.0, -1.0, np.inf, 2.0, 1.0]])
        p = np.array([[5.0, 5.0, 5.0, 5.0, 2.0, -3.0]])
        r = self.one_frame(p, g)
        self.assertEqual(r["depth_pixels"], 2)
        # The valid pixels: (2, 2) exact and (1e-3, 1) after clamping the negative prediction.
        self.assertAlmostEqual(r["mae"], (1.0 - 1e-3) / 2, places=12)
        self.assertAlmostEqual(r["mre"], (1.0 - 1e-3) / 2, places=12)
        self.assertAlmostEqual(r["rmse_log"], math.sqrt(math.log(1e-3) ** 2 / 2), places=9)
        self.assertEqual(r["delta1"], 0.5)

    def test_pixel_weighted_over_frames(self):
        # One frame of 1 pixel off by 1 m, one of 3 exact pixels: MAE 1/4, not the mean 1/2.
        m = Metrics(C, FLOOR)
        m.add_frame(np.array([[2.0]]), np.array([[1.0]]), flat_labels(1, 1), flat_labels(1, 1))
        m.add_frame(np.full((1, 3), 1.0), np.full((1, 3), 1.0), flat_labels(1, 3),
                    flat_labels(1, 3))
        r = m.result()
        self.assertEqual(r["frames"], 2)
        self.assertEqual(r["mae"], 0.25)
        self.assertEqual(r["mre"], 0.25)
        self.assertEqual(r["rmse"], 0.5)
        self.assertEqual(r["delta1"], 0.75)

    def test_no_valid_pixel_gives_none(self):
        r = self.one_frame(np.ones((1, 2)), np.full((1, 2), np.nan))
        self.assertEqual(r["depth_pixels"], 0)
        for key in ("mre", "mae", "rmse", "rmse_log", "delta1", "delta2", "delta3"):
            self.assertIsNone(r[key], key)


class SemanticMetricsTest(unittest.TestCase):
    def test_known_confusion(self):
        # gt:   1 1 1 2 2 0 0 9 9 9
        # pred: 1 1 2 2 0 5 9 9 9 200
        # class 1: TP 2, FN 1 (as 2), FP 0  -> IoU 2/3, Acc 2/3
        # class 2: TP 1, FP 1 (a 1), FN 1 (as 0) -> IoU 1/3, Acc 1/2
        # class 9: TP 2, FN 1 (as 200), FP 0 (the 9 on a '<UNK>' pixel is ignored) -> 2/3, 2/3
        # class 5: predicted only on an ignored pixel: no gt, no FP -> IoU None, not in the mean
        gt = np.array([[1, 1, 1, 2, 2, 0, 0, 9, 9, 9]], dtype=np.uint8)
        pred = np.array([[1, 1, 2, 2, 0, 5, 9, 9, 9, 200]], dtype=np.uint8)
        m = Metrics(C, FLOOR)
        m.add_frame(np.ones(gt.shape), np.ones(gt.shape), pred, gt)
        r = m.result()
        iou, acc = r["class_iou"], r["class_acc"]
        self.assertAlmostEqual(iou[1], 2 / 3, places=12)
        self.assertAlmostEqual(iou[2], 1 / 3, places=12)
        self.assertAlmostEqual(iou[9], 2 / 3, places=12)
        self.assertAlmostEqual(acc[1], 2 / 3, places=12)
        self.assertAlmostEqual(acc[2], 1 / 2, places=12)
        self.assertAlmostEqual(acc[9], 2 / 3, places=12)
        self.assertIsNone(iou[5])
        self.assertIsNone(acc[5])
        self.assertIsNone(iou[0])
        self.assertAlmostEqual(r["miou"], (2 / 3 + 1 / 3 + 2 / 3) / 3, places=12)
        self.assertAlmostEqual(r["macc"], (2 / 3 + 1 / 2 + 2 / 3) / 3, places=12)
        self.assertAlmostEqual(r["floor_iou"], 2 / 3, places=12)
        self.assertEqual(r["classes_present"], 3)

    def test_false_positive_of_an_absent_class_lowers_nothing_but_its_own_iou(self):
        # Class 3 never occurs in gt, but is predicted on a class-1 pixel: IoU_3 = 0, and it
        # does not enter the mean; class 1 loses the pixel as FN.
        gt = np.array([[1, 1, 1, 1]], dtype=np.uint8)
        pred = np.array([[1, 1, 1, 3]], dtype=np.uint8)
        m = Metrics(C, FLOOR)
        m.add_frame(np.ones(gt.shape), np.ones(gt.shape), pred, gt)
        r = m.result()
        self.assertEqual(r["class_iou"][3], 0.0)
        self.assertIsNone(r["class_acc"][3])
        self.assertEqual(r["miou"], 0.75)
        self.assertEqual(r["macc"], 0.75)
        self.assertIsNone(r["floor_iou"])

    def test_counts_add_over_frames(self):
        m = Metrics(C, FLOOR)
        a = np.array([[9, 9]], dtype=np.uint8)
        m.add_frame(np.ones(a.shape), np.ones(a.shape), a, a)
        m.add_frame(np.ones((1, 2)), np.ones((1, 2)), np.array([[12, 12]], dtype=np.uint8), a)
        r = m.result()
        # Floor: TP 2, FN 2 -> 1/2. Wall: FP 2, no gt -> 0, outside the mean.
        self.assertEqual(r["floor_iou"], 0.5)
        self.assertEqual(r["class_iou"][12], 0.0)
        self.assertEqual(r["miou"], 0.5)

    def test_bad_arguments(self):
        with self.assertRaises(ValueError):
            Metrics(1, 0)
        with self.assertRaises(ValueError):
            Metrics(C, C)
        m = Metrics(C, FLOOR)
        with self.assertRaises(ValueError):
            m.add_frame(np.ones((2, 2)), np.ones((2, 3)), flat_labels(2, 2), flat_labels(2, 2))


class SectorMetricsTest(unittest.TestCase):
    def test_sector_ranges_rules(self):
        states = [FREE, OBSTACLE, OBSTACLE, UNKNOWN]
        ranges = [3.0, 2.5, 12.0, 7.0]
        pred = metrics.sector_ranges(states, ranges, 10.0, 0.0)
        gt = metrics.sector_ranges(states, ranges, 10.0, np.nan)
        np.testing.assert_array_equal(pred, [10.0, 2.5, 10.0, 0.0])
        np.testing.assert_array_equal(gt[:3], [10.0, 2.5, 10.0])
        self.assertTrue(np.isnan(gt[3]))

    def test_median_and_mean_over_frames(self):
        m = Metrics(C, FLOOR)
        one = np.ones((1, 1))
        lab = flat_labels(1, 1)
        # Frame 1 errors: 1, 0 (third sector skipped: gt unknown). Frame 2: 10 (predicted
        # unknown counts as 0 m against a free 10 m), 3.
        m.add_frame(one, one, lab, lab, [3.0, 5.0, 0.0], [2.0, 5.0, np.nan],
                    [False, False, True])
        m.add_frame(one, one, lab, lab, [0.0, 1.0], [10.0, 4.0], [True, False])
        r = m.result()
        self.assertEqual(r["sector_count"], 4)
        self.assertEqual(r["sector_err_median_m"], 2.0)  # mean of the middle two, 1 and 3
        self.assertEqual(r["sector_err_mean_m"], 3.5)
        # 3 vs 2 is the overrun; 0 vs 10 and 1 vs 4 the phantoms; the unknown prediction over
        # unknown truth is skipped, so one of four is a predicted unknown.
        self.assertEqual(r["sector_overrun_fraction"], 0.25)
        self.assertEqual(r["sector_phantom_fraction"], 0.5)
        self.assertEqual(r["sector_unknown_fraction"], 0.25)

    def test_odd_count_median_and_no_sectors(self):
        m = Metrics(C, FLOOR)
        one = np.ones((1, 1))
        lab = flat_labels(1, 1)
        r = m.result()
        for key in ("sector_err_median_m", "sector_overrun_fraction", "sector_phantom_fraction",
                    "sector_unknown_fraction"):
            self.assertIsNone(r[key], key)
        m.add_frame(one, one, lab, lab, [1.0, 2.0, 9.0], [1.5, 0.0, 4.0], [False] * 3)
        r = m.result()
        self.assertEqual(r["sector_err_median_m"], 2.0)
        self.assertAlmostEqual(r["sector_err_mean_m"], 7.5 / 3, places=12)
        # 2 vs 0 and 9 vs 4 overrun; nothing is under half (1 vs 1.5 is two thirds).
        self.assertAlmostEqual(r["sector_overrun_fraction"], 2 / 3, places=12)
        self.assertEqual(r["sector_phantom_fraction"], 0.0)
        self.assertEqual(r["sector_unknown_fraction"], 0.0)
        with self.assertRaises(ValueError):
            m.add_frame(one, one, lab, lab, [1.0], None)
        with self.assertRaises(ValueError):
            m.add_frame(one, one, lab, lab, [1.0], [1.0])  # no pred_unknown
        with self.assertRaises(ValueError):
            m.add_frame(one, one, lab, lab, [1.0], [1.0], [False, True])

    def one_frame_flags(self, pred_states, pred_ranges, gt_states, gt_ranges, max_range=6.0):
        """The sector result of one frame from states and float32 ranges, as eval has them."""
        pred_ranges = np.asarray(pred_ranges, dtype=np.float32)
        gt_ranges = np.asarray(gt_ranges, dtype=np.float32)
        pred = metrics.sector_ranges(pred_states, pred_ranges, max_range, 0.0)
        gt = metrics.sector_ranges(gt_states, gt_ranges, max_range, np.nan)
        m = Metrics(C, FLOOR)
        one = np.ones((1, 1))
        lab = flat_labels(1, 1)
        m.add_frame(one, one, lab, lab, pred, gt, np.asarray(pred_states) == UNKNOWN)
        return m.result()

    def test_overrun_is_strict_and_in_float64(self):
        # float32(2.3) is just below 2 + 0.3, the next float32 just above; float32(5.7) is just
        # below 5.7, so a free prediction (the 6 m cap) overruns it by more than 0.3 m, and the
        # next float32 not. An obstacle beyond the cap against free truth is 6 vs 6.
        up = float(np.nextafter(np.float32(2.3), np.float32(np.inf)))
        up57 = float(np.nextafter(np.float32(5.7), np.float32(np.inf)))
        for pred, gt, want in (((OBSTACLE, 2.3), (OBSTACLE, 2.0), 0.0),
                               ((OBSTACLE, up), (OBSTACLE, 2.0), 1.0),
                               ((FREE, 0.0), (OBSTACLE, 5.7), 1.0),
                               ((FREE, 0.0), (OBSTACLE, up57), 0.0),
                               ((OBSTACLE, 9.0), (FREE, 0.0), 0.0),
                               ((OBSTACLE, 1.0), (OBSTACLE, 1.0), 0.0)):
            r = self.one_frame_flags([pred[0]], [pred[1]], [gt[0]], [gt[1]])
            self.assertEqual(r["sector_overrun_fraction"], want, (pred, gt))
            self.assertEqual(r["sector_phantom_fraction"], 0.0, (pred, gt))

    def test_phantom_is_strict_and_counts_predicted_unknowns(self):
        below = float(np.nextafter(np.float32(2.0), np.float32(0.0)))
        r = self.one_frame_flags([OBSTACLE, OBSTACLE, UNKNOWN, UNKNOWN, OBSTACLE],
                                 [2.0, below, 3.0, 1.0, 0.0],
                                 [OBSTACLE, OBSTACLE, FREE, UNKNOWN, OBSTACLE],
                                 [4.0, 4.0, 0.0, 2.0, 0.0])
        # Exactly half is not a phantom, a float step under is; the predicted unknown against
        # free (0 vs 6) is one and the only unknown counted (the one over unknown truth is
        # skipped); 0 m against 0 m truth is neither.
        self.assertEqual(r["sector_count"], 4)
        self.assertEqual(r["sector_phantom_fraction"], 0.5)
        self.assertEqual(r["sector_unknown_fraction"], 0.25)
        self.assertEqual(r["sector_overrun_fraction"], 0.0)


class LoadSceneTest(unittest.TestCase):
    def test_reads_the_scenegen_encoding(self):
        with tempfile.TemporaryDirectory() as d:
            stem = os.path.join(d, "000003")
            rgb = np.zeros((2, 4, 3), dtype=np.uint8)
            rgb[0, 1] = (10, 20, 30)
            Image.fromarray(rgb, "RGB").save(stem + "_rgb.png")
            units = np.array([[512, 1024, 65535, 256], [1, 0, 1280, 51200]], dtype=np.uint16)
            Image.fromarray(units, "I;16").save(stem + "_depth.png")
            labels = np.array([[9, 12, 4, 1], [0, 13, 9, 9]], dtype=np.uint8)
            Image.fromarray(labels, "L").save(stem + "_labels.png")
            meta = {"width": 4, "height": 2,
                    "sectors": {"count": 3, "max_range": 10.0, "range_m": [10.0, 2.5, 11.0],
                                "state": ["free", "obstacle", "obstacle"]}}
            with open(stem + ".json", "w", encoding="utf-8") as f:
                json.dump(meta, f)
            s = metrics.load_scene(d, 3)
        np.testing.assert_array_equal(s["rgb"], rgb)
        np.testing.assert_array_equal(s["labels"], labels)
        want = np.array([[1.0, 2.0, np.nan, 0.5], [1 / 512, 0.0, 2.5, 100.0]])
        np.testing.assert_array_equal(s["depth"], want)
        np.testing.assert_array_equal(s["gt_sectors"], [10.0, 2.5, 10.0])
        self.assertEqual(s["meta"]["width"], 4)


class EvalFixtureTest(unittest.TestCase):
    def test_script_regenerates_the_committed_fixture(self):
        committed = os.path.join(helpers.REPO, "tests", "fixtures", "eval")
        with tempfile.TemporaryDirectory() as d:
            r = helpers.run_tool("make_eval_fixture.py", "--out", d)
            self.assertEqual(r.returncode, 0, r.stderr)
            names = sorted(os.listdir(d))
            self.assertEqual(names, sorted(os.listdir(committed)))
            for name in names:
                if name.endswith(".npy"):
                    a = np.load(os.path.join(d, name))
                    b = np.load(os.path.join(committed, name))
                    self.assertEqual(a.dtype, b.dtype, name)
                    np.testing.assert_array_equal(a, b, err_msg=name)
            with open(os.path.join(d, "golden.json"), encoding="utf-8") as f:
                fresh = json.load(f)
            with open(os.path.join(committed, "golden.json"), encoding="utf-8") as f:
                self.assertEqual(fresh, json.load(f))
        # The fixture covers what it promises: an even sector count (median of two) and a class
        # that never occurs in the ground truth.
        self.assertGreater(fresh["metrics"]["sector_count"], 0)
        self.assertEqual(fresh["metrics"]["sector_count"] % 2, 0)
        self.assertIsNone(fresh["metrics"]["class_acc"][3])  # the class absent from the truth
        for key in ("sector_overrun_fraction", "sector_phantom_fraction",
                    "sector_unknown_fraction"):
            self.assertGreater(fresh["metrics"][key], 0.0, key)


if __name__ == "__main__":
    unittest.main()
