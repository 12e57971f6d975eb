# SPDX-License-Identifier: Apache-2.0
"""The joint loss against analytic cases."""

import math
import unittest

import torch

from tests import helpers  # noqa: F401  (thread count)
from fredsnet import losses


class BerhuTest(unittest.TestCase):
    def test_piecewise(self):
        c = torch.tensor(0.5)
        e = torch.tensor([-0.25, 0.5, 1.0, -2.0])
        want = [0.25, 0.5, (1.0 + 0.25) / 1.0, (4.0 + 0.25) / 1.0]
        self.assertEqual([round(float(v), 6) for v in losses.berhu(e, c)], want)

    def test_adaptive_threshold_is_a_fifth_of_the_max(self):
        e = torch.tensor([0.1, 1.0, -10.0])
        valid = torch.tensor([True, True, True])
        c = 2.0
        want = (0.1 + 1.0 + (100.0 + c * c) / (2 * c)) / 3
        self.assertAlmostEqual(float(losses.adaptive_berhu(e, valid)), want, places=5)

    def test_invalid_elements_ignored(self):
        # c = 0.2 from the valid maximum (1.0), not from the invalid 1000.
        e = torch.tensor([1.0, 0.1, 1000.0])
        got = losses.adaptive_berhu(e, torch.tensor([True, True, False]))
        self.assertAlmostEqual(float(got), ((1.0 + 0.04) / 0.4 + 0.1) / 2, places=5)


class SobelTest(unittest.TestCase):
    def test_vertical_ramp(self):
        rows = torch.arange(8, dtype=torch.float32).view(1, 1, 8, 1).expand(1, 1, 8, 6)
        gx, gy = losses.sobel(rows * 0.5)
        self.assertTrue(torch.all(gx == 0))
        # Interior rows: (1 + 2 + 1) * (0.5 * 2) = 4.
        self.assertTrue(torch.allclose(gy[0, 0, 1:-1], torch.full((6, 6), 4.0)))

    def test_columns_wrap(self):
        d = torch.zeros(1, 1, 4, 8)
        d[..., 0] = 1.0
        gx, _ = losses.sobel(d)
        # Column 7's right neighbour is column 0 across the seam.
        self.assertTrue(torch.allclose(gx[0, 0, 1:-1, 7], torch.full((2,), 4.0)))
        self.assertTrue(torch.allclose(gx[0, 0, 1:-1, 1], torch.full((2,), -4.0)))


def _one_hot_logits(labels, num_classes, scale=20.0):
    return torch.nn.functional.one_hot(labels, num_classes).permute(0, 3, 1, 2).float() * scale


class JointLossTest(unittest.TestCase):
    def setUp(self):
        g = torch.Generator().manual_seed(3)
        self.gt_depth = 1.0 + 3.0 * torch.rand(2, 1, 8, 16, generator=g)
        self.labels = torch.randint(0, 4, (2, 8, 16), generator=g)
        self.fn = losses.JointLoss(torch.ones(4))

    def test_perfect_prediction_costs_only_cross_entropy(self):
        t = self.fn(self.gt_depth.clone(), _one_hot_logits(self.labels, 4), self.gt_depth,
                    self.labels)
        for k in ("dep", "mar", "obj"):
            self.assertAlmostEqual(float(t[k]), 0.0, places=6, msg=k)
        self.assertLess(float(t["seg"]), 1e-6)
        self.assertAlmostEqual(float(t["total"]), 9.0 * float(t["seg"]), places=5)

    def test_margin_term(self):
        pred = self.gt_depth.clone()
        pred[0, 0, 0, 0] = self.gt_depth.max() + 2.0       # max too high by 2 (new max)
        pred[1, 0, 3, 3] = 0.0                              # min too low
        t = self.fn(pred, _one_hot_logits(self.labels, 4), self.gt_depth, self.labels)
        want = (2.0 ** 2 + float(self.gt_depth.min()) ** 2) / 2.0
        self.assertAlmostEqual(float(t["mar"]), want, places=4)

    def test_constant_offset_depth_term(self):
        # e = 0.3 everywhere: c = 0.06 < |e|, so berHu = (0.09 + 0.0036) / 0.12; gradients 0.
        t = self.fn(self.gt_depth + 0.3, _one_hot_logits(self.labels, 4), self.gt_depth,
                    self.labels)
        self.assertAlmostEqual(float(t["dep"]), (0.09 + 0.0036) / 0.12, places=4)
        # Every pixel is labelled right, so each class map differs by 0.3 where it is set.
        self.assertAlmostEqual(float(t["obj"]), 0.3 / 4, places=5)

    def test_invalid_depth_takes_no_part(self):
        gt = self.gt_depth.clone()
        gt[:, :, :, :8] = float("nan")
        pred = gt.nan_to_num(0.0).clone()
        pred[:, :, :, :8] = 100.0                            # nonsense where gt is invalid
        t = self.fn(pred, _one_hot_logits(self.labels, 4), gt, self.labels)
        self.assertAlmostEqual(float(t["mar"]), 0.0, places=6)
        self.assertTrue(math.isfinite(float(t["total"])))
        self.assertAlmostEqual(float(t["obj"]), 0.0, places=6)

    def test_wrong_labels_cost_object_depth(self):
        wrong = (self.labels + 1) % 4
        t = self.fn(self.gt_depth.clone(), _one_hot_logits(wrong, 4), self.gt_depth, self.labels)
        # Each pixel's depth lands in the wrong class map and is missing from the right one.
        want = 2.0 * float(self.gt_depth.mean()) / 4
        self.assertAlmostEqual(float(t["obj"]), want, places=5)


class ClassWeightsTest(unittest.TestCase):
    def test_bounds_and_ignored(self):
        w = losses.class_weights([0.3, 0.5, 0.0, 1e-4])
        self.assertEqual(float(w[0]), 0.0)      # class 0 ignored
        self.assertEqual(float(w[2]), 0.0)      # never seen
        self.assertAlmostEqual(float(w[1]), 1.0 / math.log(1.52), places=5)
        self.assertLess(float(w[3]), 1.0 / math.log(1.02) + 1e-4)
        self.assertGreater(float(w[3]), float(w[1]))


if __name__ == "__main__":
    unittest.main()
