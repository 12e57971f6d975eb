# SPDX-License-Identifier: Apache-2.0
"""Integer simulator of panonav's int8 primitives (docs/QUANTISATION.md), in numpy int64.

Every function here computes exactly what the C++ kernels compute (src/kernels/s8_*): the
quantisation of weights and activations, the int8 convolution's int32 accumulation, the
requantisation with its rounding (round half away from zero), ReLU/PReLU fused into it, and
the rescaling add. tests/kernels/s8_qsim_fixture_test.cpp checks the C++ reference against
fixtures written from this module (tools/make_int8_fixture.py) bit for bit.
"""

import math

import numpy as np

MIN_MULTIPLIER = 1 << 30
MIN_CONV_SHIFT = 31
MAX_SHIFT = 62


def round_half_away(v):
    """Nearest integer, ties away from zero, of float64 values (exact for |v| < 2^52)."""
    v = np.asarray(v, dtype=np.float64)
    return np.sign(v) * np.floor(np.abs(v) + 0.5)


def rounding_rshift(p, n):
    """round(p / 2^n), ties away from zero, for int64 p (|p| < 2^62) and 1 <= n <= 62.

    The biased form (p + 2^(n-1) - [p < 0]) >> n with numpy's arithmetic shift, as the SIMD
    kernels compute it (the C++ scalar reference uses the sign-magnitude form)."""
    p = np.asarray(p, dtype=np.int64)
    n = np.asarray(n, dtype=np.int64)
    half = np.left_shift(np.int64(1), n - 1)
    return np.right_shift(p + half - (p < 0).astype(np.int64), n)


def _split(real):
    """(m, e) with |real| ~ m * 2^(e - 31), m in [2^30, 2^31]: frexp and a rounded mantissa."""
    f, e = math.frexp(abs(real))
    m = int(math.floor(f * 2147483648.0 + 0.5))
    if m == 1 << 31:
        m >>= 1
        e += 1
    return m, e


def conv_multiplier(real):
    """(multiplier, rshift) of a convolution's real factor, as s8_conv_multiplier in C++.

    |real| must be below 1 after rounding; below 2^-32 it flushes to (0, 31)."""
    real = float(real)
    if not math.isfinite(real):
        raise ValueError("real factor is not finite")
    if real == 0.0:
        return 0, MIN_CONV_SHIFT
    m, e = _split(real)
    rshift = 31 - e
    if rshift < MIN_CONV_SHIFT:
        raise ValueError(f"|real factor| {real!r} must be below 1 (widen the output scale)")
    if rshift > MAX_SHIFT:
        return 0, MIN_CONV_SHIFT
    return (-m if real < 0 else m), rshift


def add_multipliers(real_a, real_b):
    """(a_multiplier, b_multiplier, rshift) on one shift, as s8_add_multipliers in C++."""
    real_a, real_b = float(real_a), float(real_b)
    big = real_a if abs(real_a) > abs(real_b) else real_b
    if big == 0.0:
        return 0, 0, MIN_CONV_SHIFT
    rshift = 31 - _split(big)[1]
    if rshift < 1 or rshift > MAX_SHIFT:
        raise ValueError(f"|real factor| {big!r} outside [2^-32, 2^30)")

    def on_scale(r):
        m = int(math.floor(math.ldexp(abs(r), rshift) + 0.5))
        return -m if r < 0 else m

    return on_scale(real_a), on_scale(real_b), rshift


def weight_scales(w):
    """Per output channel (axis 0) scale max|w| / 127 in float32; 1.0 for an all-zero channel."""
    w = np.asarray(w, dtype=np.float32)
    amax = np.abs(w.reshape(w.shape[0], -1)).max(axis=1)
    return np.where(amax > 0, amax / np.float32(127.0), np.float32(1.0)).astype(np.float32)


def quantize_weights(w):
    """(int8 weights, float32 scales): symmetric per output channel, values in [-127, 127]."""
    w = np.asarray(w, dtype=np.float32)
    s = weight_scales(w)
    shape = (-1,) + (1,) * (w.ndim - 1)
    q = round_half_away(w / s.reshape(shape))  # float32 division, then exact rounding
    return np.clip(q, -127, 127).astype(np.int8), s


def activation_params(lo, hi):
    """(scale, zero_point) for a calibrated real range, widened to contain 0.

    scale = (hi - lo) / 255 in float32 (1.0 if the range is empty),
    zero_point = clamp(round_half_away(-128 - lo / scale), -128, 127)."""
    lo = np.float32(min(float(lo), 0.0))
    hi = np.float32(max(float(hi), 0.0))
    scale = np.float32((hi - lo) / np.float32(255.0)) if hi > lo else np.float32(1.0)
    zp = int(np.clip(round_half_away(np.float64(-128.0) - np.float64(lo / scale)), -128, 127))
    return scale, zp


def quantize(x, scale, zero_point):
    """clamp(round_half_away(x / scale) + zero_point, -128, 127), the division in float32."""
    v = np.asarray(x, dtype=np.float32) / np.float32(scale)
    q = round_half_away(v) + zero_point
    return np.clip(np.nan_to_num(q, nan=zero_point), -128, 127).astype(np.int8)


def dequantize(q, scale, zero_point):
    return (np.asarray(q, dtype=np.float32) - np.float32(zero_point)) * np.float32(scale)


def quantize_bias(b, s_in, s_w):
    """int32 bias at scale s_in * s_w[c] (float64 product of the float32 scales)."""
    scale = np.float64(s_in) * np.asarray(s_w, dtype=np.float64)
    q = round_half_away(np.asarray(b, dtype=np.float64) / scale)
    if np.any(np.abs(q) > 2**31 - 1):
        raise ValueError("bias does not fit int32 at its scale")
    return q.astype(np.int32)


def conv_requant_params(s_in, s_w, s_out, slopes=None):
    """Per channel (multiplier, rshift, neg_multiplier, neg_rshift) int32 arrays [4, cout].

    real[c] = float64(s_in) * float64(s_w[c]) / float64(s_out); the negative side (PReLU)
    is real[c] * float64(slope[c]), rounded once; without slopes it equals the positive side."""
    out = np.zeros((4, len(s_w)), dtype=np.int32)
    for c, sw in enumerate(np.asarray(s_w, dtype=np.float32)):
        real = float(np.float64(s_in) * np.float64(sw) / np.float64(s_out))
        out[0, c], out[1, c] = conv_multiplier(real)
        neg = real * float(np.float64(slopes[c])) if slopes is not None else real
        out[2, c], out[3, c] = conv_multiplier(neg)
    return out


def requantize(acc, requant, zero_point, qmin=-128, qmax=127, activation="none"):
    """int8 outputs of int32 accumulators [..., cout] with per-channel requant [4, cout].

    activation: 'none', 'relu' (clamp below at the zero point) or 'prelu' (negative
    accumulators use the neg_* multiplier and shift)."""
    acc = np.asarray(acc, dtype=np.int64)
    if np.any(acc > 2**31 - 1) or np.any(acc < -(2**31)):
        raise ValueError("accumulator outside int32")
    mult = requant[0].astype(np.int64)
    shift = requant[1].astype(np.int64)
    if activation == "prelu":
        neg = acc < 0
        mult = np.where(neg, requant[2].astype(np.int64), mult)
        shift = np.where(neg, requant[3].astype(np.int64), shift)
    y = rounding_rshift(acc * mult, shift) + zero_point
    lo = max(qmin, zero_point) if activation == "relu" else qmin
    return np.clip(y, lo, qmax).astype(np.int8)


def conv2d_acc(x, w, bias, in_zero_point, stride=1, pad=0, padding="zero"):
    """int64 accumulators [out_h, out_w, cout] of an int8 conv: x [H, W, Cin] int8, w OHWI.

    acc = bias + sum w * (x - z), zero padding contributing nothing (a padded x equals z),
    circular padding wrapping both axes (numpy 'wrap')."""
    x = np.asarray(x, dtype=np.int64) - in_zero_point
    w = np.asarray(w, dtype=np.int64)
    cout, kh, kw, cin = w.shape
    if pad > 0:
        mode = "wrap" if padding == "circular" else "constant"
        x = np.pad(x, ((pad, pad), (pad, pad), (0, 0)), mode=mode)
    hp, wp = x.shape[:2]
    oh, ow = (hp - kh) // stride + 1, (wp - kw) // stride + 1
    acc = np.zeros((oh, ow, cout), dtype=np.int64)
    for ky in range(kh):
        for kx in range(kw):
            patch = x[ky:ky + (oh - 1) * stride + 1:stride, kx:kx + (ow - 1) * stride + 1:stride]
            acc += patch @ w[:, ky, kx, :].T
    if bias is not None:
        acc += np.asarray(bias, dtype=np.int64)
    return acc


def conv2d(x, w, bias, in_zero_point, requant, out_zero_point, stride=1, pad=0,
           padding="zero", activation="none", qmin=-128, qmax=127):
    """The int8 convolution with fused requantisation: int8 [out_h, out_w, cout]."""
    acc = conv2d_acc(x, w, bias, in_zero_point, stride, pad, padding)
    return requantize(acc, requant, out_zero_point, qmin, qmax, activation)


def add(a, b, a_zero_point, b_zero_point, a_multiplier, b_multiplier, rshift, out_zero_point,
        qmin=-128, qmax=127):
    """out = clamp(z + round((a - za) * ma + (b - zb) * mb, rshift), qmin, qmax)."""
    s = ((np.asarray(a, dtype=np.int64) - a_zero_point) * a_multiplier +
         (np.asarray(b, dtype=np.int64) - b_zero_point) * b_multiplier)
    return np.clip(rounding_rshift(s, rshift) + out_zero_point, qmin, qmax).astype(np.int8)
