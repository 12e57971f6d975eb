# SPDX-License-Identifier: Apache-2.0
"""The study's fp32 reference and folding against the reference Spectra module, and its
integer paths on a small random block."""

import unittest

import numpy as np
import torch

from fredsnet import qfft, spectral_study
from fredsnet.blocks import Spectra


def random_spectra(c, seed):
    torch.manual_seed(seed)
    s = Spectra(c)
    for bn in (s.inConv[1], s.midConv[1]):
        bn.running_mean.uniform_(-0.2, 0.2)
        bn.running_var.uniform_(0.5, 2.0)
        bn.weight.data.uniform_(0.5, 1.5)
        bn.bias.data.uniform_(-0.2, 0.2)
    s.AF1.weight.data.uniform_(0.0, 0.4)
    s.AF2.weight.data.uniform_(0.0, 0.4)
    return s.eval()


class TestStudyReference(unittest.TestCase):
    def test_float_block_is_the_module_between_af1_and_outconv(self):
        s = random_spectra(8, 0)
        x = torch.randn(1, 8, 16, 32)
        with torch.no_grad():
            a = s.AF1(s.inConv[1](s.inConv[0](x)))
            want = s(x)
            a_hwc = a[0].permute(1, 2, 0).numpy()
            r = spectral_study.float_block(s, a_hwc)
            t = torch.from_numpy(r + a_hwc).permute(2, 0, 1)[None]
            got = s.outConv(t)
        torch.testing.assert_close(got, want, rtol=1e-5, atol=1e-5)

    def test_fold_mid_matches_conv_then_bn(self):
        s = random_spectra(8, 1)
        w, b, sl = spectral_study.fold_mid(s)
        x = torch.randn(1, 4, 3, 5)
        with torch.no_grad():
            want = s.midConv[1](s.midConv[0](x))[0].permute(1, 2, 0).numpy()
        got = x[0].permute(1, 2, 0).numpy() @ w.T + b
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-5)
        np.testing.assert_array_equal(sl, s.AF2.weight.detach().numpy())

    def test_band_headroom_and_paths(self):
        s = random_spectra(8, 2)
        rng = np.random.default_rng(3)
        cal = spectral_study.BlockCalibration()
        frames = [np.abs(rng.normal(0.3, 0.5, (16, 32, 4))).astype(np.float32) for _ in range(3)]
        for a in frames:
            cal.add(a, spectral_study.float_block(s, a))
        _, _, p1 = spectral_study.build_params(s, cal, "octave", 1.0, 8, 1.0)
        _, _, p2 = spectral_study.build_params(s, cal, "octave", 1.25, 8, 2.0)
        dc = p1.bmap[0, 0]
        self.assertAlmostEqual(p2.band_scale[dc] / p1.band_scale[dc], 2.0, places=5)
        self.assertAlmostEqual(p2.band_scale[1] / p1.band_scale[1], 1.25, places=5)
        self.assertEqual(qfft.num_bands(p1.bmap), 5 * 6)


if __name__ == "__main__":
    unittest.main()
