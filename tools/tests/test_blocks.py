# SPDX-License-Identifier: Apache-2.0
"""Building blocks against analytic or independently computed expectations."""

import unittest

import numpy as np
import torch

from fredsnet import blocks, configs
from fredsnet.model import FreDSNet
from tests import helpers  # noqa: F401


def shift_kernel_conv(c: int, dy: int, dx: int) -> blocks.CircConv:
    """A 3x3 CircConv whose output pixel (i, j) is input pixel (i + dy, j + dx)."""
    conv = blocks.CircConv(c, c, "none", False, 3)
    with torch.no_grad():
        conv.Conv.weight.zero_()
        conv.Conv.bias.zero_()
        for ch in range(c):
            conv.Conv.weight[ch, ch, 1 + dy, 1 + dx] = 1.0
    return conv.eval()


class CircularPaddingTest(unittest.TestCase):
    def test_wraps_top_bottom_and_left_right(self):
        h, w = 5, 7
        x = torch.arange(2 * h * w, dtype=torch.float32).view(1, 2, h, w)
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                with torch.no_grad():
                    y = shift_kernel_conv(2, dy, dx)(x)
                for i in range(h):
                    for j in range(w):
                        self.assertEqual(float(y[0, 1, i, j]),
                                         float(x[0, 1, (i + dy) % h, (j + dx) % w]),
                                         (dy, dx, i, j))

    def test_corner_sees_opposite_corner(self):
        x = torch.zeros(1, 1, 4, 6)
        x[0, 0, 3, 5] = 1.0  # bottom-right
        with torch.no_grad():
            y = shift_kernel_conv(1, -1, -1)(x)
        self.assertEqual(float(y[0, 0, 0, 0]), 1.0)
        self.assertEqual(float(y.sum()), 1.0)

    def test_activation_and_bn_follow_flags(self):
        conv = blocks.CircConv(3, 4, "relu", True, 3).eval()
        x = torch.randn(1, 3, 6, 8)
        with torch.no_grad():
            y = conv(x)
            manual = torch.relu(conv.bn(conv.Conv(torch.nn.functional.pad(
                x, (1, 1, 1, 1), mode="circular"))))
        self.assertTrue(torch.equal(y, manual))


class ResamplingTest(unittest.TestCase):
    def test_down_is_2x2_mean_on_even_sizes(self):
        g = torch.Generator().manual_seed(3)
        for h, w in ((2, 2), (6, 10), (16, 32)):
            x = torch.randn(1, 3, h, w, generator=g)
            mean = x.view(1, 3, h // 2, 2, w // 2, 2).mean(dim=(3, 5))
            self.assertTrue(torch.allclose(blocks.down(x), mean, atol=1e-6), (h, w))

    def test_up_half_pixel_weights(self):
        # align_corners=False: output 2i+1 lies 3/4 of the way from input i to i+1.
        x = torch.tensor([[[[0.0, 4.0, 8.0]]]]).repeat(1, 1, 2, 1)
        y = blocks.up(x)[0, 0, 0]
        np.testing.assert_allclose(y.numpy(), [0, 1, 3, 5, 7, 8], atol=1e-6)

    def test_up_aligned_keeps_corners_and_identity(self):
        x = torch.randn(1, 2, 3, 5)
        self.assertIs(blocks.up_aligned(x, 1), x)
        y = blocks.up_aligned(x, 4)
        self.assertEqual(tuple(y.shape), (1, 2, 12, 20))
        for i, j in ((0, 0), (0, -1), (-1, 0), (-1, -1)):
            self.assertAlmostEqual(float(y[0, 1, i, j]), float(x[0, 1, i, j]), places=6)
        # align_corners=True: output column k samples input at k * (5 - 1) / (20 - 1).
        k = 7
        pos = k * 4 / 19
        lo = int(pos)
        expect = x[0, 0, 0, lo] * (lo + 1 - pos) + x[0, 0, 0, lo + 1] * (pos - lo)
        self.assertAlmostEqual(float(y[0, 0, 0, k]), float(expect), places=5)


def spectra_numpy(s: blocks.Spectra, x: np.ndarray) -> np.ndarray:
    """docs/FREDSNET.md's Spectra, steps 1-6, in float64 numpy."""
    def conv1x1(conv, t):
        w = conv.weight.detach().double().numpy()[:, :, 0, 0]
        return np.einsum("oc,chw->ohw", w, t) + conv.bias.detach().double().numpy()[:, None, None]

    def bn(m, t):
        p = {k: getattr(m, k).detach().double().numpy()[:, None, None]
             for k in ("weight", "bias", "running_mean", "running_var")}
        return (t - p["running_mean"]) / np.sqrt(p["running_var"] + m.eps) * p["weight"] + p["bias"]

    def prelu(m, t):
        a = m.weight.detach().double().numpy()[:, None, None]
        return np.where(t >= 0, t, a * t)

    a = prelu(s.AF1, bn(s.inConv[1], conv1x1(s.inConv[0], x)))
    spec = np.fft.rfft2(a)
    half = spec.shape[-1]
    g = prelu(s.AF2, bn(s.midConv[1], conv1x1(s.midConv[0],
                                              np.concatenate([spec.real, spec.imag], -1))))
    back = np.fft.irfft2(g[..., :half] + 1j * g[..., half:], s=a.shape[-2:])
    return conv1x1(s.outConv, back + a)


class SpectraTest(unittest.TestCase):
    def test_matches_numpy_formulation(self):
        torch.manual_seed(5)
        s = blocks.Spectra(8)
        for m in s.modules():
            if isinstance(m, torch.nn.BatchNorm2d):
                m.running_mean.uniform_(-0.2, 0.2)
                m.running_var.uniform_(0.5, 1.5)
        with torch.no_grad():
            s.AF1.weight.uniform_(0.1, 0.4)
            s.AF2.weight.uniform_(0.1, 0.4)
        s.eval()
        for h, w in ((6, 12), (3, 8), (1, 2)):
            x = torch.randn(1, 8, h, w)
            with torch.no_grad():
                y = s(x)[0].double().numpy()
            np.testing.assert_allclose(y, spectra_numpy(s, x[0].double().numpy()),
                                       rtol=1e-4, atol=1e-4, err_msg=str((h, w)))


class NetworkTest(unittest.TestCase):
    def test_outputs_shapes_relu_and_normalisation(self):
        cfg = configs.get("tiny50")
        torch.manual_seed(0)
        model = FreDSNet(cfg).eval()
        seen = {}

        def keep_input(module, inputs, output):
            seen["in"] = inputs[0]

        model.feature_extractor.encoder.conv1.register_forward_hook(keep_input)
        x = torch.rand(1, 3, cfg.input_h, cfg.input_w)
        with torch.no_grad():
            depth, logits, named = model(x, return_intermediates=True)
        self.assertEqual(tuple(depth.shape), (1, 1, 32, 64))
        self.assertEqual(tuple(logits.shape), (1, 5, 32, 64))
        self.assertGreaterEqual(float(depth.min()), 0.0)
        self.assertGreaterEqual(float(logits.min()), 0.0)
        mean = torch.tensor([0.485, 0.456, 0.406]).view(1, 3, 1, 1)
        std = torch.tensor([0.229, 0.224, 0.225]).view(1, 3, 1, 1)
        self.assertTrue(torch.allclose(seen["in"], (x - mean) / std, atol=1e-6))
        scales = {"x1": 4, "x2": 8, "x3": 16, "x4": 32, "f1": 4, "f4": 32, "z": 32,
                  "d1": 32, "d2": 16, "d3": 8, "d4": 4, "d5": 2, "d6": 1}
        for name, s in scales.items():
            self.assertEqual(tuple(named[name].shape[2:]), (32 // s, 64 // s), name)
        self.assertEqual(named["z"].shape[1], cfg.latent)
        self.assertEqual(named["d6"].shape[1], cfg.decoder_tail[1])


if __name__ == "__main__":
    unittest.main()
