# SPDX-License-Identifier: Apache-2.0
"""The real-image checks' measures on depth maps and scans worked out by hand."""
import math
import unittest

import numpy as np

from real_image_checks import depression, floor_height_cv, sector_agreement


def flat_floor(height_m, h=64, w=128):
    """Depth of a flat floor `height_m` below the camera, floor labels below the horizon."""
    dep = depression(h, w)
    depth = np.where(dep > 0, height_m / np.sin(np.maximum(dep, 1e-9)), np.inf)
    labels = np.where(dep > 0, 9, 12).astype(np.uint8)
    return depth, labels


class FloorHeightCvTest(unittest.TestCase):
    def test_a_flat_floor_gives_no_variation_at_any_scale(self):
        for height in (0.3, 1.6):
            depth, labels = flat_floor(height)
            self.assertAlmostEqual(floor_height_cv(depth, labels), 0.0, places=9)
            self.assertAlmostEqual(floor_height_cv(depth * 2.5, labels), 0.0, places=9)

    def test_two_halves_at_one_and_two_metres_give_a_third(self):
        # Left half of the image a floor 1 m down, right half 2 m: equal pixel counts, so the
        # implied heights have mean 1.5 and standard deviation 0.5.
        d1, labels = flat_floor(1.0)
        d2, _ = flat_floor(2.0)
        depth = d1.copy()
        depth[:, 64:] = d2[:, 64:]
        self.assertAlmostEqual(floor_height_cv(depth, labels), 1.0 / 3.0, places=9)

    def test_too_few_floor_pixels_is_not_a_number(self):
        depth, labels = flat_floor(1.0)
        labels[:] = 12
        self.assertTrue(math.isnan(floor_height_cv(depth, labels)))

    def test_depression_is_zero_at_the_horizon_and_a_right_angle_at_the_nadir(self):
        dep = depression(4, 8)
        # Rows 0..3 centre at elevations 67.5, 22.5, -22.5, -67.5 degrees.
        np.testing.assert_allclose(dep[:, 0], np.radians([-67.5, -22.5, 22.5, 67.5]))


class SectorAgreementTest(unittest.TestCase):
    def test_pairs_within_a_quarter_agree_and_the_median_log_is_their_middle(self):
        sectors = [
            {"boundary_m": 1.0, "depth_obstacle_m": 1.2},  # |log| 0.182: agrees
            {"boundary_m": 2.0, "depth_obstacle_m": 1.0},  # 0.693: does not
            {"boundary_m": 1.0, "depth_obstacle_m": 1.0},  # 0: agrees
            {"boundary_m": None, "depth_obstacle_m": 1.0},  # no pair
        ]
        agree, med, pairs = sector_agreement(sectors)
        self.assertEqual(pairs, 3)
        self.assertAlmostEqual(agree, 2.0 / 3.0)
        self.assertAlmostEqual(med, math.log(1.2))

    def test_no_pairs(self):
        agree, med, pairs = sector_agreement([{"boundary_m": None, "depth_obstacle_m": None}])
        self.assertEqual(pairs, 0)
        self.assertTrue(math.isnan(agree) and math.isnan(med))


if __name__ == "__main__":
    unittest.main()
