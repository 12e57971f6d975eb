#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the fixed-point spectral path fixtures: int8 inputs through the integer model
(tools/fredsnet/qfft.py), which tests/fft/fixed_fixture_test.cpp recomputes with the C++
kernels (tools/spectral_study/fixed_rfft2.cpp, spectral_s8.cpp) and compares bit for bit.

    make_fixed_fft_fixture.py [--out tests/fixtures/fixed_fft]

Per case (H x W, C channels): the int8 block input with its zero point, the forward spectrum,
a random in-range inverse input and its inverse, and the whole spectral block (per band int8
mid conv with PReLU, inverse, requantised r + a) with every integer parameter. int8 values are
stored widened to int32.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fredsnet import qfft, qsim  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (h, w, channels): every radix mix (n = 1, 2, 4, 8, 32, ...), H = 1, W = 2, wide and tall.
CASES = [(1, 2, 3), (2, 4, 5), (4, 8, 4), (8, 16, 8), (16, 8, 3), (32, 64, 4), (1, 32, 2),
         (64, 2, 3), (16, 32, 6)]


def block_params(rng, h, w, c, a_q, z_a, s_a):
    wf = (rng.standard_normal((c, c)) / np.sqrt(c)).astype(np.float32)
    bf = (0.2 * rng.standard_normal(c)).astype(np.float32)
    slopes = rng.uniform(-0.3, 0.6, c).astype(np.float32)
    bmap = qfft.band_map(h, w, "octave")
    spec = qfft.forward(a_q, z_a)
    s_x = np.float64(s_a) / (1 << qfft.frac_bits(h, w))
    band_scale = (qfft.band_absmax(spec, bmap) * s_x / 127.0).astype(np.float32)
    # Output range from the float block on the dequantised input.
    a = qsim.dequantize(a_q, s_a, z_a).astype(np.float64)
    f = np.fft.rfft2(a, axes=(0, 1))
    g = np.concatenate([f.real, f.imag], axis=1) @ wf.T.astype(np.float64) + bf
    g = np.where(g < 0, g * slopes, g)
    bins = w // 2 + 1
    r = np.fft.irfft2(g[:, :bins] + 1j * g[:, bins:], s=(h, w), axes=(0, 1))
    s_out, z_out = qsim.activation_params((r + a).min(), (r + a).max())
    return qfft.SpectralParams(h, w, wf, bf, slopes, s_a, z_a, band_scale, s_out, z_out, bmap)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(REPO, "tests", "fixtures", "fixed_fft"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rng = np.random.default_rng(20261214)

    def save(name, arr, dtype=np.int32):
        np.save(os.path.join(args.out, name), np.ascontiguousarray(np.asarray(arr, dtype=dtype)))

    for i, (h, w, c) in enumerate(CASES):
        z_a = int(rng.integers(-128, 128))
        # Activation-like input: mostly above the zero point, some of the full range.
        a_q = np.clip(rng.normal(z_a + 40, 50, size=(h, w, c)), -128, 127).astype(np.int8)
        spec = qfft.forward(a_q, z_a)
        lim = qfft.INV_LIMIT
        g_in = rng.integers(-lim, lim + 1, size=(h, 2 * (w // 2 + 1), c)).astype(np.int32)
        r_in = qfft.inverse(g_in)
        s_a = np.float32(0.02)
        p = block_params(rng, h, w, c, a_q, z_a, s_a)
        _, g, r, out = qfft.spectral_block(a_q, p)
        tag = "case%d_" % i
        save(tag + "meta.npy", [h, w, c, z_a, qfft.frac_bits(h, w), p.z_out, p.out_r, p.out_a,
                                p.out_shift, qfft.num_bands(p.bmap)])
        save(tag + "a.npy", a_q)
        save(tag + "spec.npy", spec)
        save(tag + "inv_in.npy", g_in)
        save(tag + "inv_out.npy", r_in)
        save(tag + "band.npy", p.bmap, np.uint8)
        save(tag + "q_mult.npy", p.q_mult)
        save(tag + "w.npy", p.w_q)
        save(tag + "bias.npy", p.bias_q)
        save(tag + "g_mult.npy", p.g_mult)
        save(tag + "g.npy", g)
        save(tag + "r.npy", r)
        save(tag + "out.npy", out)
    print("wrote %d cases to %s" % (len(CASES), args.out))


if __name__ == "__main__":
    main()
