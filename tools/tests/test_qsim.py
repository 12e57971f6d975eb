# SPDX-License-Identifier: Apache-2.0
"""tools/fredsnet/qsim.py's rounding and quantisation rules against values worked out by hand
(the same values tests/kernels/s8_requant_test.cpp checks in C++)."""

import unittest

import numpy as np

from fredsnet import qsim


class RoundingTest(unittest.TestCase):
    def test_rounding_rshift_ties_away_from_zero(self):
        cases = [(5, 1, 3), (-5, 1, -3), (3, 1, 2), (-3, 1, -2), (1, 1, 1), (-1, 1, -1),
                 (7, 2, 2), (-7, 2, -2), (6, 2, 2), (-6, 2, -2), (5, 2, 1), (-5, 2, -1),
                 (0, 31, 0), (-1, 31, 0), (1 << 30, 31, 1), ((1 << 30) - 1, 31, 0),
                 (-(1 << 30), 31, -1), (-(1 << 30) + 1, 31, 0),
                 ((1 << 62) - 1, 62, 1), (-(1 << 62) + 1, 62, -1), (3 << 60, 62, 1)]
        for p, n, want in cases:
            self.assertEqual(int(qsim.rounding_rshift(p, n)), want, (p, n))
        p = np.array([c[0] for c in cases], dtype=np.int64)
        n = np.array([c[1] for c in cases], dtype=np.int64)
        np.testing.assert_array_equal(qsim.rounding_rshift(p, n), [c[2] for c in cases])

    def test_round_half_away(self):
        np.testing.assert_array_equal(qsim.round_half_away([0.5, -0.5, 1.5, -2.5, 0.49999997]),
                                      [1, -1, 2, -3, 0])


class MultiplierTest(unittest.TestCase):
    def test_conv_multiplier(self):
        self.assertEqual(qsim.conv_multiplier(0.5), (1 << 30, 31))
        self.assertEqual(qsim.conv_multiplier(0.75), (1610612736, 31))
        self.assertEqual(qsim.conv_multiplier(-0.25), (-(1 << 30), 32))
        self.assertEqual(qsim.conv_multiplier(1.0 / 3.0), (1431655765, 32))
        self.assertEqual(qsim.conv_multiplier(0.5 - 2.0**-40), (1 << 30, 31))
        self.assertEqual(qsim.conv_multiplier(2.0**-32), (1 << 30, 62))
        self.assertEqual(qsim.conv_multiplier(2.0**-33), (0, 31))
        self.assertEqual(qsim.conv_multiplier(0.0), (0, 31))
        for bad in (1.0, 1.0 - 2.0**-40, -1.5):
            with self.assertRaises(ValueError):
                qsim.conv_multiplier(bad)

    def test_add_multipliers(self):
        self.assertEqual(qsim.add_multipliers(0.5, 0.25), (1 << 30, 1 << 29, 31))
        self.assertEqual(qsim.add_multipliers(-0.1, 3.0), (-53687091, 3 << 29, 29))


class RequantTest(unittest.TestCase):
    def setUp(self):
        # factor 0.5 (2^30 @ 31); PReLU side -0.25 (-2^30 @ 32)
        self.rq = np.array([[1 << 30], [31], [-(1 << 30)], [32]], dtype=np.int32)

    def r(self, acc, act="none", qmax=127):
        return int(qsim.requantize(np.array([acc]), self.rq, -10, -128, qmax, act)[0])

    def test_requantize(self):
        self.assertEqual(self.r(7), -6)       # 3.5 -> 4
        self.assertEqual(self.r(-7), -14)     # -3.5 -> -4
        self.assertEqual(self.r(1000), 127)
        self.assertEqual(self.r(-1000), -128)
        self.assertEqual(self.r(-7, "relu"), -10)
        self.assertEqual(self.r(-6, "prelu"), -8)   # 1.5 -> 2
        self.assertEqual(self.r(-10, "prelu"), -7)  # 2.5 -> 3
        self.assertEqual(self.r(7, "prelu"), -6)
        self.assertEqual(self.r(1000, qmax=0), 0)


class QuantiseTest(unittest.TestCase):
    def test_quantize(self):
        q = qsim.quantize(np.array([0.5, -0.5, 2.5, 0.49999997, 1e9, -1e9], np.float32), 1.0, 0)
        np.testing.assert_array_equal(q, [1, -1, 3, 0, 127, -128])
        self.assertEqual(int(qsim.quantize(np.float32(1.0), 0.25, -3)), 1)

    def test_weights_symmetric_per_channel(self):
        w = np.array([[1.27, -0.635, 0.0], [0.0, 0.0, 0.0], [-2.0, 1.0, 0.5]], np.float32)
        q, s = qsim.quantize_weights(w)
        np.testing.assert_allclose(s, [0.01, 1.0, 2.0 / 127], rtol=1e-6)
        np.testing.assert_array_equal(q, [[127, -64, 0], [0, 0, 0], [-127, 64, 32]])  # 63.5, 31.75

    def test_activation_params_contain_zero(self):
        s, z = qsim.activation_params(-1.0, 3.0)
        self.assertAlmostEqual(float(s), 4.0 / 255, places=7)
        self.assertEqual(z, -64)  # -128 + 1 / (4 / 255) = -64.25 -> -64
        s, z = qsim.activation_params(0.5, 2.0)  # widened to [0, 2]
        self.assertEqual(z, -128)
        self.assertEqual(int(qsim.quantize(np.float32(0.0), s, z)), z)

    def test_bias(self):
        np.testing.assert_array_equal(qsim.quantize_bias([0.3, -0.25], 0.5, [0.1, 0.2]),
                                      [6, -3])  # 6.0, -2.5 -> -3


class ConvAddTest(unittest.TestCase):
    def test_conv_zero_padding_adds_nothing_and_circular_wraps(self):
        x = np.arange(12, dtype=np.int8).reshape(3, 4, 1)
        w = np.zeros((1, 3, 3, 1), np.int8)
        w[0, 0, 1, 0] = 1  # the pixel above
        acc = qsim.conv2d_acc(x, w, None, 5, 1, 1, "circular")
        np.testing.assert_array_equal(acc[0, :, 0], [8 - 5, 9 - 5, 10 - 5, 11 - 5])
        acc = qsim.conv2d_acc(x, w, None, 5, 1, 1, "zero")
        np.testing.assert_array_equal(acc[0, :, 0], [0, 0, 0, 0])
        np.testing.assert_array_equal(acc[1, :, 0], [-5, -4, -3, -2])

    def test_add(self):
        ma, mb, sh = qsim.add_multipliers(0.5, 0.25)
        self.assertEqual(int(qsim.add(10, -4, 0, 2, ma, mb, sh, 1)), 5)  # 5 - 1.5 = 3.5 -> 4, +1


if __name__ == "__main__":
    unittest.main()
