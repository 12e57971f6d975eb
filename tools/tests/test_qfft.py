# SPDX-License-Identifier: Apache-2.0
"""The integer spectral model (fredsnet.qfft) against numpy's float64 FFTs and hand-derived
values: forward and inverse within a few steps, the exact round trip, the full-scale DC, the
band map, the multipliers, and the whole block against the float block it stands for."""

import unittest

import numpy as np

from fredsnet import qfft, qsim


class TestTransform(unittest.TestCase):
    SIZES = [(1, 2), (2, 4), (4, 8), (8, 16), (16, 4), (1, 64), (32, 64)]

    def test_forward_is_the_dft_scaled_by_2_to_the_f(self):
        rng = np.random.default_rng(1)
        for h, w in self.SIZES:
            q = rng.integers(-128, 128, size=(h, w, 2)).astype(np.int8)
            spec = qfft.forward(q, 7).astype(np.float64)
            ref = np.fft.rfft2(q.astype(np.float64) - 7, axes=(0, 1)) * 2.0 ** qfft.frac_bits(h, w)
            bins = w // 2 + 1
            err = np.abs(spec[:, :bins] + 1j * spec[:, bins:] - ref).max()
            self.assertLess(err, 2.0 + 0.02 * h * w, (h, w))

    def test_full_scale_dc_is_exact_and_inside_the_budget(self):
        for h, w in self.SIZES:
            q = np.full((h, w, 1), 127, dtype=np.int8)
            spec = qfft.forward(q, -128)
            dc = 255 * h * w << qfft.frac_bits(h, w)
            self.assertEqual(int(spec[0, 0, 0]), dc)
            self.assertLessEqual(dc, 2**30)
            self.assertEqual(int(np.abs(spec).max()), dc)

    def test_inverse_is_irfft2_at_the_input_scale(self):
        rng = np.random.default_rng(2)
        for h, w in self.SIZES:
            bins = w // 2 + 1
            g = rng.integers(-qfft.INV_LIMIT, qfft.INV_LIMIT + 1, size=(h, 2 * bins, 2))
            r = qfft.inverse(g.astype(np.int32))
            ref = np.fft.irfft2(g[:, :bins] + 1j * g[:, bins:], s=(h, w), axes=(0, 1))
            self.assertLess(np.abs(r - ref).max(), 4.0, (h, w))

    def test_round_trip_recovers_the_int8_input(self):
        rng = np.random.default_rng(3)
        for h, w in self.SIZES:
            q = rng.integers(-128, 128, size=(h, w, 3)).astype(np.int8)
            spec = qsim.rounding_rshift(qfft.forward(q, -20).astype(np.int64), 3)
            r = qfft.inverse(spec.astype(np.int32)).astype(np.float64)
            back = r / 2.0 ** (qfft.frac_bits(h, w) - 3)
            np.testing.assert_array_equal(np.round(back), q.astype(np.float64) + 20)

    def test_int16_alternative_stays_in_int16_and_loses_the_small_terms(self):
        h, w = 32, 64
        q = np.full((h, w, 1), 127, dtype=np.int8)
        spec = qfft.forward_int16(q, -128)  # asserts |values| < 2^15 itself
        self.assertEqual(int(spec[0, 0, 0]), 255 << 6)  # DC / (H W) * 2^6
        rng = np.random.default_rng(6)
        q = np.clip(rng.normal(40, 30, (h, w, 2)), -128, 127).astype(np.int8)
        ref = np.fft.rfft2(q.astype(np.float64), axes=(0, 1))
        ref = np.concatenate([ref.real, ref.imag], axis=1)
        e16 = qfft.forward_int16(q, 0) * (h * w / 64.0) - ref
        e32 = qfft.forward(q, 0) / 2.0 ** qfft.frac_bits(h, w) - ref
        self.assertGreater(np.abs(e16).mean(), 1000 * np.abs(e32).mean())

    def test_twiddles(self):
        self.assertEqual(qfft.twiddle(0, 8), (1 << 30, 0))
        self.assertEqual(qfft.twiddle(2, 8), (0, -(1 << 30)))
        self.assertEqual(qfft.twiddle(1, 8), (759250125, -759250125))
        self.assertEqual(qfft.radices(128), [4, 4, 4, 2])
        self.assertEqual(qfft.frac_bits(128, 256), 7)
        self.assertIsNone(qfft.frac_bits(4096, 4096))


class TestBandsAndMultipliers(unittest.TestCase):
    def test_octave_bands(self):
        b = qfft.band_map(8, 16, "octave")  # rows fy 0..4 -> octaves 0..3, cols fx 0..8 -> 0..4
        self.assertEqual(b.shape, (8, 9))
        self.assertEqual(b[0, 0], 0)          # DC alone
        self.assertEqual(b[0, 1], 1)          # fx = 1
        self.assertEqual(b[0, 2], b[0, 3])    # fx 2, 3 share an octave
        self.assertNotEqual(b[0, 3], b[0, 4])
        self.assertEqual(b[1, 0], b[7, 0])    # k1 and H - k1 fold together
        self.assertEqual(b[4, 8], 3 * 5 + 4)
        self.assertEqual(qfft.num_bands(qfft.band_map(8, 16, "single")), 1)

    def test_fixed_multiplier(self):
        for real in (0.75, 1e-3, 3.0, 12345.678, -0.3):
            m, n = qfft.fixed_multiplier(real)
            self.assertTrue(2**30 <= abs(m) < 2**31 or (abs(m) == 2**30))
            self.assertTrue(1 <= n <= 62)
            self.assertAlmostEqual(m / 2.0**n, real, delta=abs(real) * 2**-30)
        self.assertEqual(qfft.fixed_multiplier(0.0), (0, 62))
        self.assertEqual(qfft.fixed_multiplier(1e-20), (0, 62))
        with self.assertRaises(ValueError):
            qfft.fixed_multiplier(2.0**31)


class TestBlock(unittest.TestCase):
    def test_integer_block_follows_the_float_block(self):
        """The integer block's r + a against the float block on the dequantised input: the
        error stays within a few int8 output steps (a bound, not the study's figure)."""
        rng = np.random.default_rng(4)
        h, w, c = 16, 32, 4
        z_a, s_a = -100, np.float32(0.01)
        yy, xx = np.meshgrid(np.arange(h), np.arange(w), indexing="ij")
        base = 60 + 40 * np.sin(2 * np.pi * xx / w)[:, :, None] + rng.normal(0, 10, (h, w, c))
        a_q = np.clip(np.round(base + z_a), -128, 127).astype(np.int8)
        wf = (rng.standard_normal((c, c)) / np.sqrt(c)).astype(np.float32)
        bf = (0.1 * rng.standard_normal(c)).astype(np.float32)
        sl = np.full(c, 0.25, dtype=np.float32)
        a = qsim.dequantize(a_q, s_a, z_a).astype(np.float64)
        f = np.fft.rfft2(a, axes=(0, 1))
        g = np.concatenate([f.real, f.imag], axis=1) @ wf.T.astype(np.float64) + bf
        g = np.where(g < 0, g * sl, g)
        bins = w // 2 + 1
        r = np.fft.irfft2(g[:, :bins] + 1j * g[:, bins:], s=(h, w), axes=(0, 1))
        s_out, z_out = qsim.activation_params((r + a).min(), (r + a).max())
        bmap = qfft.band_map(h, w)
        spec = qfft.forward(a_q, z_a)
        s_x = np.float64(s_a) / 2**qfft.frac_bits(h, w)
        scale = (qfft.band_absmax(spec, bmap) * s_x / 127).astype(np.float32)
        p = qfft.SpectralParams(h, w, wf, bf, sl, s_a, z_a, scale, s_out, z_out, bmap)
        _, _, r_int, out = qfft.spectral_block(a_q, p)
        r_fixed = r_int.astype(np.float64) * p.s_g
        self.assertLess(np.abs(r_fixed - r).max(), 0.05 * np.abs(r).max())
        got = qsim.dequantize(out, s_out, z_out)
        self.assertLess(np.abs(got - (r + a)).max(), 4 * s_out)
        # The worst accumulator of any band lands exactly at the inverse's limit.
        self.assertLessEqual(np.abs(qfft.mid_conv(qfft.quantize_spectrum(spec, p), p)).max(),
                             qfft.INV_LIMIT)


if __name__ == "__main__":
    unittest.main()
