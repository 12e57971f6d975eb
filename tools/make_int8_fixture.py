#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the int8 simulator fixtures: small convolutions and adds quantised and computed by
tools/fredsnet/qsim.py, which tests/kernels/s8_qsim_fixture_test.cpp recomputes with the C++
reference and compares bit for bit.

    make_int8_fixture.py [--out tests/fixtures/int8]

Each case starts from float data (weights, bias, PReLU slopes, an input, calibrated ranges),
runs the whole integer pipeline (scales, zero points, quantised weights and bias, multipliers,
convolution, requantisation) and stores every integer the C++ side needs plus the float scales
it re-derives the multipliers from. All arrays are .npy: int32 (int8 values widened) or float32.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fredsnet import qsim  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

ACTIVATIONS = {"none": 0, "relu": 1, "prelu": 2}

# (h, w, cin, cout, k, stride, padding, activation)
CONVS = [
    (5, 7, 8, 6, 3, 1, "zero", "prelu"),
    (6, 8, 5, 9, 3, 2, "circular", "relu"),
    (4, 4, 16, 4, 1, 1, "zero", "none"),
    (12, 16, 3, 8, 7, 2, "zero", "relu"),
    (5, 6, 12, 20, 3, 1, "circular", "prelu"),
    (6, 6, 24, 17, 1, 2, "zero", "prelu"),
]


def conv_case(rng, h, w, cin, cout, k, stride, padding, activation):
    pad = k // 2
    wf = (rng.standard_normal((cout, k, k, cin)) / np.sqrt(k * k * cin)).astype(np.float32)
    wf[0] *= 0.01  # one channel with a much smaller range: per-channel scales matter
    bf = (0.1 * rng.standard_normal(cout)).astype(np.float32)
    slopes = rng.uniform(-0.3, 0.6, cout).astype(np.float32)
    x = (rng.standard_normal((h, w, cin)) * 1.5 + 0.3).astype(np.float32)

    s_in, z_in = qsim.activation_params(x.min(), x.max())
    xq = qsim.quantize(x, s_in, z_in)
    wq, s_w = qsim.quantize_weights(wf)
    bq = qsim.quantize_bias(bf, s_in, s_w)
    # Output range calibrated from the float layer on the dequantised input.
    xd = qsim.dequantize(xq, s_in, z_in)
    xp = np.pad(xd, ((pad, pad), (pad, pad), (0, 0)),
                mode="wrap" if padding == "circular" else "constant")
    oh, ow = (h + 2 * pad - k) // stride + 1, (w + 2 * pad - k) // stride + 1
    acc_f = np.zeros((oh, ow, cout), dtype=np.float64)
    for ky in range(k):
        for kx in range(k):
            patch = xp[ky:ky + (oh - 1) * stride + 1:stride, kx:kx + (ow - 1) * stride + 1:stride]
            acc_f += patch.astype(np.float64) @ wf[:, ky, kx, :].T.astype(np.float64)
    yf = acc_f + bf
    if activation == "relu":
        yf = np.maximum(yf, 0)
    elif activation == "prelu":
        yf = np.where(yf > 0, yf, yf * slopes)
    s_out, z_out = qsim.activation_params(yf.min(), yf.max())
    requant = qsim.conv_requant_params(s_in, s_w, s_out,
                                       slopes if activation == "prelu" else None)
    out = qsim.conv2d(xq, wq, bq, z_in, requant, z_out, stride, pad, padding, activation)
    meta = np.array([h, w, cin, cout, k, stride, pad, int(padding == "circular"),
                     ACTIVATIONS[activation], z_in, z_out, -128, 127, 1], dtype=np.int32)
    scales = np.concatenate([[s_in, s_out], s_w, slopes]).astype(np.float32)
    return {"meta": meta, "x": x, "xq": xq, "w": wq, "bias": bq, "scales": scales,
            "requant": requant, "out": out}


def add_case(rng, alpha, relu):
    alpha = np.float32(alpha)  # stored as float32: the multipliers come from that value
    a_f = (rng.standard_normal((4, 5, 6)) * 2.0).astype(np.float32)
    b_f = (rng.standard_normal((4, 5, 6)) * 0.7 + 0.2).astype(np.float32)
    s_a, z_a = qsim.activation_params(a_f.min(), a_f.max())
    s_b, z_b = qsim.activation_params(b_f.min(), b_f.max())
    y = a_f + alpha * b_f
    if relu:
        y = np.maximum(y, 0)
    s_o, z_o = qsim.activation_params(y.min(), y.max())
    real_a = float(np.float64(s_a) / np.float64(s_o))
    real_b = float(np.float64(alpha) * np.float64(s_b) / np.float64(s_o))
    ma, mb, sh = qsim.add_multipliers(real_a, real_b)
    aq, bq = qsim.quantize(a_f, s_a, z_a), qsim.quantize(b_f, s_b, z_b)
    qmin = z_o if relu else -128
    out = qsim.add(aq, bq, z_a, z_b, ma, mb, sh, z_o, qmin, 127)
    meta = np.array([z_a, z_b, z_o, qmin, 127, ma, mb, sh], dtype=np.int32)
    scales = np.array([s_a, s_b, s_o, alpha], dtype=np.float32)
    return {"meta": meta, "a": aq, "b": bq, "scales": scales, "out": out}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(REPO, "tests", "fixtures", "int8"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rng = np.random.default_rng(20261214)
    cases = {f"conv{i}": conv_case(rng, *c) for i, c in enumerate(CONVS)}
    cases["add0"] = add_case(rng, 1.0, False)   # residual add
    cases["add1"] = add_case(rng, -0.37, False)  # learned scalar, negative
    cases["add2"] = add_case(rng, 0.8, True)    # with a fused ReLU
    total = 0
    for name, arrays in cases.items():
        for key, arr in arrays.items():
            arr = np.asarray(arr)
            arr = arr.astype(np.float32 if arr.dtype.kind == "f" else np.int32)
            path = os.path.join(args.out, f"{name}_{key}.npy")
            np.save(path, np.ascontiguousarray(arr))
            total += os.path.getsize(path)
    print(f"wrote {len(cases)} cases, {total} bytes, to {args.out}")


if __name__ == "__main__":
    main()
