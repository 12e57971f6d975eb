# SPDX-License-Identifier: Apache-2.0
"""Augmentation keeps RGB, depth and labels of a panorama in register."""

import unittest

import torch

from tests import helpers  # noqa: F401
from fredsnet.augment import augment_batch


def _column_coded(n, h, w):
    cols = torch.arange(w, dtype=torch.float32).view(1, 1, 1, w).expand(n, 1, h, w)
    rows = torch.arange(h, dtype=torch.float32).view(1, 1, h, 1).expand(n, 1, h, w)
    rgb = torch.cat([cols / w, rows / h, torch.full((n, 1, h, w), 0.5)], dim=1)
    depth = cols + 1000.0 * rows
    labels = (cols[:, 0] + 1000 * rows[:, 0]).long()
    return rgb, depth, labels


class AugmentTest(unittest.TestCase):
    def test_geometry_moves_all_three_together(self):
        n, h, w = 6, 4, 16
        rgb, depth, labels = _column_coded(n, h, w)
        g = torch.Generator().manual_seed(5)
        r, d, lab = augment_batch(rgb, depth, labels, g, colour=0.0)
        self.assertEqual(r.shape, rgb.shape)
        self.assertTrue(torch.equal(d[:, 0].long(), lab))
        self.assertTrue(torch.allclose(r[:, 0] * w, d[:, 0] % 1000.0, atol=1e-4))
        for i in range(n):
            # Rows never move; each row is a rotation (possibly mirrored) of 0..w-1.
            self.assertTrue(torch.equal(d[i, 0] // 1000.0, depth[i, 0] // 1000.0))
            row = d[i, 0, 0].long().tolist()
            step = (row[1] - row[0]) % w
            self.assertIn(step, (1, w - 1))
            self.assertEqual(sorted(row), list(range(w)))
            self.assertTrue(all((row[j + 1] - row[j]) % w == step for j in range(w - 1)))

    def test_mirror_and_shift_both_occur(self):
        rgb, depth, labels = _column_coded(64, 2, 8)
        g = torch.Generator().manual_seed(9)
        _, d, _ = augment_batch(rgb, depth, labels, g, colour=0.0)
        first = d[:, 0, 0, 0].long().tolist()
        mirrored = [int((d[i, 0, 0, 1] - d[i, 0, 0, 0]) % 8 == 7) for i in range(64)]
        self.assertGreater(len(set(first)), 4)
        self.assertTrue(0 < sum(mirrored) < 64)

    def test_colour_stays_in_range_and_leaves_targets(self):
        rgb, depth, labels = _column_coded(4, 4, 8)
        g = torch.Generator().manual_seed(1)
        r, d, lab = augment_batch(rgb, depth, labels, g, colour=0.5)
        self.assertGreaterEqual(float(r.min()), 0.0)
        self.assertLessEqual(float(r.max()), 1.0)
        self.assertTrue(torch.equal(d[:, 0].long(), lab))

    def test_deterministic_by_generator(self):
        rgb, depth, labels = _column_coded(3, 4, 8)
        a = augment_batch(rgb, depth, labels, torch.Generator().manual_seed(2))
        b = augment_batch(rgb, depth, labels, torch.Generator().manual_seed(2))
        for x, y in zip(a, b):
            self.assertTrue(torch.equal(x, y))


if __name__ == "__main__":
    unittest.main()
