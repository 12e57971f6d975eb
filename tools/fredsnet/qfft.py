# SPDX-License-Identifier: Apache-2.0
"""Integer model of panonav's fixed-point spectral path (docs/QUANTISATION.md, "The spectral
path: float island vs integer"), in numpy int64, bit for bit what tools/spectral_study/fixed_rfft2.cpp and
tools/spectral_study/spectral_s8.cpp compute (tests/fft/fixed_fixture_test.cpp checks that on fixtures
written by tools/make_fixed_fft_fixture.py).

The transform:
- forward: int8 input q with zero point z -> x = (q - z) * 2^F (int32), F fixed per plan so
  that H * W * 255 * 2^F <= 2^30; a W/2-point complex FFT per row of x[2n] + i x[2n+1], the
  real/complex split, then an H-point complex FFT per column. No scaling: every twiddle
  product is rounded once (round half away from zero) from an exact int64 sum.
- inverse: the spectrum (int32, components <= 2^27) -> inverse H-point FFT per column, the
  complex-to-real split, inverse W/2-point FFT per row; each radix-r stage divides by r in the
  same single rounding as its twiddle product, the split by 2, so the output carries torch's
  1/(H W) and stays at the input's scale.

Twiddles are Q30 int32: round_half_away(cos, sin * 2^30) of the double angle, exact at
multiples of a quarter turn. Radix 4 stages first, then one radix 2 if needed (powers of two
only), in the self-sorting Stockham order of src/fft/complex_fft.cpp.
"""

import functools
import math

import numpy as np

from . import qsim

TW_BITS = 30
# Spectrum components entering the inverse are clamped to this (the requantisation's scale is
# chosen so that it never has to act by more than one step).
INV_LIMIT = 1 << 27
FWD_BUDGET_BITS = 30


def _rshift(p, n):
    return qsim.rounding_rshift(p, n)


def is_pow2(n):
    return n >= 1 and (n & (n - 1)) == 0


def frac_bits(h, w):
    """F: the largest F >= 0 with H * W * 255 * 2^F <= 2^30 (None if even F = 0 is too big)."""
    f = 0
    if h * w * 255 > (1 << FWD_BUDGET_BITS):
        return None
    while h * w * 255 * (1 << (f + 1)) <= (1 << FWD_BUDGET_BITS):
        f += 1
    return f


@functools.lru_cache(maxsize=None)
def twiddle(k, n):
    """exp(-2 pi i k / n) as Q30 integers (re, im)."""
    k %= n
    if (4 * k) % n == 0:
        q = 4 * k // n
        return ((1, 0, -1, 0)[q] << TW_BITS, (0, -1, 0, 1)[q] << TW_BITS)
    a = -2.0 * math.pi * k / n
    re = float(qsim.round_half_away(math.cos(a) * (1 << TW_BITS)))
    im = float(qsim.round_half_away(math.sin(a) * (1 << TW_BITS)))
    return int(re), int(im)


def radices(n):
    out = []
    while n > 1:
        r = 4 if n % 4 == 0 else 2
        out.append(r)
        n //= r
    return out


def _stage(xr, xi, r, m, stride, inverse, scaled=None, tw_bits=TW_BITS):
    """One Stockham DIF stage over x [n, L] (int64 holding int32): y[(p r + t) stride + s] =
    round(tw(p t) * sum_j x[(j m + p) stride + s] w_r^(j t) / (r if inverse else 1))."""
    lanes = xr.shape[1]
    a = xr.reshape(r, m, stride, lanes)
    b = xi.reshape(r, m, stride, lanes)
    if r == 2:
        vr = [a[0] + a[1], a[0] - a[1]]
        vi = [b[0] + b[1], b[0] - b[1]]
    else:
        t0r, t0i = a[0] + a[2], b[0] + b[2]
        t1r, t1i = a[0] - a[2], b[0] - b[2]
        t2r, t2i = a[1] + a[3], b[1] + b[3]
        t3r, t3i = a[1] - a[3], b[1] - b[3]
        # Forward: w_4 = -i, y1 = t1 - i t3, y3 = t1 + i t3 (the inverse swaps them).
        y1r, y1i = t1r + t3i, t1i - t3r
        y3r, y3i = t1r - t3i, t1i + t3r
        if inverse:
            y1r, y1i, y3r, y3i = y3r, y3i, y1r, y1i
        vr = [t0r + t2r, y1r, t0r - t2r, y3r]
        vi = [t0i + t2i, y1i, t0i - t2i, y3i]
    if scaled is None:
        scaled = inverse
    shift = tw_bits + (int(r).bit_length() - 1 if scaled else 0)
    yr = np.empty((m, r, stride, lanes), dtype=np.int64)
    yi = np.empty_like(yr)
    for t in range(r):
        wr = np.empty(m, dtype=np.int64)
        wi = np.empty(m, dtype=np.int64)
        for p in range(m):
            wr[p], wi[p] = twiddle(p * t, r * m)
        if tw_bits != TW_BITS:
            wr = qsim.round_half_away(wr / float(1 << (TW_BITS - tw_bits))).astype(np.int64)
            wi = qsim.round_half_away(wi / float(1 << (TW_BITS - tw_bits))).astype(np.int64)
        if inverse:
            wi = -wi
        wr = wr[:, None, None]
        wi = wi[:, None, None]
        yr[:, t] = _rshift(vr[t] * wr - vi[t] * wi, shift)
        yi[:, t] = _rshift(vr[t] * wi + vi[t] * wr, shift)
    return yr.reshape(-1, lanes), yi.reshape(-1, lanes)


def complex_fft(xr, xi, inverse=False):
    """Complex FFT along axis 0 of [n, L] int64 arrays; the inverse divides by n."""
    n = xr.shape[0]
    stride = 1
    for r in radices(n):
        m = n // (stride * r)
        xr, xi = _stage(xr, xi, r, m, stride, inverse)
        stride *= r
    return xr, xi


def forward_int16(q, zero_point):
    """The int16 alternative measured against forward() (not an engine kernel): x = (q - z) *
    2^6 in int16, Q15 twiddles, every radix-r stage divides by r and the split by 2 (per-stage
    scaling, the only schedule that keeps a full-scale DC inside int16), so the result is the
    spectrum divided by H * W / 2^6 (one step = s_in * H * W / 2^6)."""
    h, w, c = q.shape
    n = w // 2
    x = (q.astype(np.int64) - zero_point) << 6
    zr = x[:, 0::2, :].transpose(1, 0, 2).reshape(n, h * c)
    zi = x[:, 1::2, :].transpose(1, 0, 2).reshape(n, h * c)
    stride = 1
    for r in radices(n):
        zr, zi = _stage(zr, zi, r, n // (stride * r), stride, False, True, 15)
        stride *= r
    bins = n + 1
    xr = np.empty((bins, h * c), dtype=np.int64)
    xi = np.empty_like(xr)
    for k in range(bins):
        ar, ai = zr[k % n], zi[k % n]
        br, bi = zr[(n - k) % n], zi[(n - k) % n]
        wr, wi = (int(qsim.round_half_away(v / 32768.0)) for v in twiddle(k, w))
        er, ei = ar + br, ai - bi
        orr, oi = ai + bi, br - ar
        xr[k] = _rshift((er << 15) + wr * orr - wi * oi, 17)
        xi[k] = _rshift((ei << 15) + wr * oi + wi * orr, 17)
    cr = xr.reshape(bins, h, c).transpose(1, 0, 2).reshape(h, bins * c)
    ci = xi.reshape(bins, h, c).transpose(1, 0, 2).reshape(h, bins * c)
    stride = 1
    for r in radices(h):
        cr, ci = _stage(cr, ci, r, h // (stride * r), stride, False, True, 15)
        stride *= r
    out = np.concatenate([cr.reshape(h, bins, c), ci.reshape(h, bins, c)], axis=1)
    assert np.abs(out).max(initial=0) < 2**15
    return out


def check_size(h, w):
    if not (is_pow2(h) and is_pow2(w) and w >= 2):
        raise ValueError("fixed rfft2: H and W must be powers of two, W >= 2 (got %dx%d)" % (h, w))
    if frac_bits(h, w) is None:
        raise ValueError("fixed rfft2: H * W too large")


def forward(q, zero_point):
    """q: int8 [H, W, C] -> int32 spectrum [H, 2 (W/2+1), C] (re | im), real value of one
    step = s_in / 2^F."""
    h, w, c = q.shape
    check_size(h, w)
    f = frac_bits(h, w)
    n = w // 2
    x = (q.astype(np.int64) - zero_point) << f
    # Rows: z[n] = x[2n] + i x[2n+1]; FFT along the W/2 axis with (row, channel) lanes.
    zr = x[:, 0::2, :].transpose(1, 0, 2).reshape(n, h * c)
    zi = x[:, 1::2, :].transpose(1, 0, 2).reshape(n, h * c)
    zr, zi = complex_fft(zr, zi)
    bins = n + 1
    xr = np.empty((bins, h * c), dtype=np.int64)
    xi = np.empty_like(xr)
    for k in range(bins):
        ar, ai = zr[k % n], zi[k % n]
        br, bi = zr[(n - k) % n], zi[(n - k) % n]
        wr, wi = twiddle(k, w)
        er, ei = ar + br, ai - bi
        orr, oi = ai + bi, br - ar
        xr[k] = _rshift((er << TW_BITS) + wr * orr - wi * oi, TW_BITS + 1)
        xi[k] = _rshift((ei << TW_BITS) + wr * oi + wi * orr, TW_BITS + 1)
    # [bins, H, C] -> columns: FFT along H with (bin, channel) lanes.
    cr = xr.reshape(bins, h, c).transpose(1, 0, 2).reshape(h, bins * c)
    ci = xi.reshape(bins, h, c).transpose(1, 0, 2).reshape(h, bins * c)
    cr, ci = complex_fft(cr, ci)
    out = np.concatenate([cr.reshape(h, bins, c), ci.reshape(h, bins, c)], axis=1)
    assert np.abs(out).max(initial=0) < 2**31
    return out.astype(np.int32)


def inverse(spec):
    """int32 spectrum [H, 2 (W/2+1), C] -> int32 [H, W, C], torch.irfft2 semantics (imaginary
    parts of bins 0 and W/2 ignored), divided by H * W, at the input's scale."""
    h, wf2, c = spec.shape
    bins = wf2 // 2
    n = bins - 1
    w = 2 * n
    check_size(h, w)
    s = spec.astype(np.int64)
    cr = s[:, :bins, :].reshape(h, bins * c)
    ci = s[:, bins:, :].reshape(h, bins * c)
    cr, ci = complex_fft(cr, ci, inverse=True)
    xr = cr.reshape(h, bins, c).transpose(1, 0, 2).reshape(bins, h * c)
    xi = ci.reshape(h, bins, c).transpose(1, 0, 2).reshape(bins, h * c)
    zr = np.empty((n, h * c), dtype=np.int64)
    zi = np.empty_like(zr)
    zr[0] = _rshift(xr[0] + xr[n], 1)
    zi[0] = _rshift(xr[0] - xr[n], 1)
    for k in range(1, n):
        wr, wi = twiddle(k, w)
        sr, si = xr[k] + xr[n - k], xi[k] - xi[n - k]
        dr, di = xr[k] - xr[n - k], xi[k] + xi[n - k]
        tr = dr * wr + di * wi
        ti = di * wr - dr * wi
        zr[k] = _rshift((sr << TW_BITS) - ti, TW_BITS + 1)
        zi[k] = _rshift((si << TW_BITS) + tr, TW_BITS + 1)
    zr, zi = complex_fft(zr, zi, inverse=True)
    out = np.empty((h, w, c), dtype=np.int64)
    out[:, 0::2, :] = zr.reshape(n, h, c).transpose(1, 0, 2)
    out[:, 1::2, :] = zi.reshape(n, h, c).transpose(1, 0, 2)
    assert np.abs(out).max(initial=0) < 2**31
    return out.astype(np.int32)


# ---- frequency bands -------------------------------------------------------------------

def _octave(f):
    return 0 if f == 0 else int(f).bit_length()


def _half_octave(f):
    if f < 2:
        return int(f)
    e = int(f).bit_length() - 1
    return 2 * e + ((int(f) >> (e - 1)) & 1)


def band_map(h, w, kind="octave"):
    """uint8 [H, W/2+1]: the band of every bin. 'octave': (row octave, column octave) of the
    folded frequencies fy = min(k1, H - k1), fx = k, octave 0 = frequency 0, octave j >= 1 =
    [2^(j-1), 2^j); 'half': the same with half octaves ([2^e, 1.5 2^e), [1.5 2^e, 2^(e+1)));
    'rows' / 'cols': one of the two only; 'single': one band."""
    bins = w // 2 + 1
    nbx = _octave(w // 2) + 1
    nhx = _half_octave(w // 2) + 1
    out = np.zeros((h, bins), dtype=np.uint8)
    for k1 in range(h):
        by = _octave(min(k1, h - k1))
        for k in range(bins):
            bx = _octave(k)
            if kind == "octave":
                out[k1, k] = by * nbx + bx
            elif kind == "half":
                out[k1, k] = _half_octave(min(k1, h - k1)) * nhx + _half_octave(k)
            elif kind == "rows":
                out[k1, k] = by
            elif kind == "cols":
                out[k1, k] = bx
            elif kind == "single":
                out[k1, k] = 0
            else:
                raise ValueError(kind)
    return out


def num_bands(bmap):
    return int(bmap.max()) + 1


def band_absmax(spec, bmap):
    """Per band max |component| (re and im, all channels) of an int32 spectrum."""
    h, wf2, c = spec.shape
    bins = wf2 // 2
    mag = np.maximum(np.abs(spec[:, :bins, :]), np.abs(spec[:, bins:, :])).max(axis=2)
    out = np.zeros(num_bands(bmap), dtype=np.int64)
    np.maximum.at(out, bmap.reshape(-1), mag.reshape(-1).astype(np.int64))
    return out


# ---- integer multipliers ----------------------------------------------------------------

def fixed_multiplier(real):
    """(m, n) with real ~ m / 2^n, |m| in [2^30, 2^31), 1 <= n <= 62; (0, 62) for |real| <
    2^-32; ValueError for |real| >= 2^30. Same mantissa rule as qsim.conv_multiplier."""
    real = float(real)
    if not math.isfinite(real):
        raise ValueError("real factor is not finite")
    if real == 0.0:
        return 0, 62
    m, e = qsim._split(real)
    n = 31 - e
    if n < 1:
        raise ValueError("real factor %r too large" % real)
    if n > 62:
        return 0, 62
    return (-m if real < 0 else m), n


# ---- the spectral block -----------------------------------------------------------------

class SpectralParams:
    """Everything the integer spectral block needs, derived from float scales and weights.

    w: [m, m] float32 midConv weights (BN folded), b: [m] bias, slopes: [m] PReLU;
    s_a, z_a: the block input's int8 parameters; band_scale: [bands] float32 (real value of one
    int8 step of the spectrum in that band); s_out, z_out: the int8 output (r + a)."""

    def __init__(self, h, w_img, w, b, slopes, s_a, z_a, band_scale, s_out, z_out, bmap,
                 spectrum_bits=8):
        check_size(h, w_img)
        # The spectrum's integer range: int8 (the engine's) or int16 (measured alternative).
        self.qmax = 127 if spectrum_bits == 8 else 32767
        self.h, self.w = h, w_img
        self.bmap = np.asarray(bmap, dtype=np.uint8)
        self.f = frac_bits(h, w_img)
        cout, cin = w.shape
        self.cin, self.cout = cin, cout
        self.w_q, s_w = qsim.quantize_weights(np.asarray(w, dtype=np.float32))
        self.s_w = s_w
        s_a = np.float32(s_a)
        self.s_a, self.z_a = s_a, int(z_a)
        s_x = np.float64(s_a) / float(1 << self.f)  # real value of one spectrum step
        nb = len(band_scale)
        acc_room = 2**31 - 1 - cin * 127 * self.qmax
        bs = np.asarray(band_scale, dtype=np.float32).copy()
        b = np.asarray(b, dtype=np.float64)
        for i in range(nb):
            # A band is never finer than one spectrum step, and its bias must fit.
            floor = max(s_x, float(np.max(np.abs(b) / (s_w.astype(np.float64) * acc_room))))
            if not float(bs[i]) >= floor:
                bs[i] = np.float32(floor * (1.0 + 2.0**-20))
        self.band_scale = bs
        self.q_mult = np.zeros((nb, 2), dtype=np.int64)  # spectrum step -> int8 step
        for i in range(nb):
            self.q_mult[i] = fixed_multiplier(s_x / np.float64(bs[i]))
        self.bias_q = np.zeros((nb, cout), dtype=np.int64)
        for i in range(nb):
            self.bias_q[i] = qsim.quantize_bias(b, bs[i], s_w)
        sl = np.asarray(slopes, dtype=np.float64)
        wsum = np.abs(self.w_q.astype(np.int64)).sum(axis=1)
        worst = 0.0
        for i in range(nb):
            acc_max = (np.abs(self.bias_q[i]) + self.qmax * wsum).astype(np.float64)
            a = acc_max * np.float64(bs[i]) * s_w.astype(np.float64) * np.maximum(1.0, np.abs(sl))
            worst = max(worst, float(a.max()))
        # Scale of the inverse's input: the worst accumulator of any band lands on INV_LIMIT.
        self.s_g = worst / INV_LIMIT if worst > 0 else 1.0
        self.g_mult = np.zeros((nb, 4, cout), dtype=np.int64)  # m, n, neg m, neg n
        for i in range(nb):
            for o in range(cout):
                real = np.float64(bs[i]) * np.float64(s_w[o]) / self.s_g
                self.g_mult[i, 0, o], self.g_mult[i, 1, o] = fixed_multiplier(real)
                self.g_mult[i, 2, o], self.g_mult[i, 3, o] = fixed_multiplier(real * sl[o])
        self.s_out, self.z_out = np.float32(s_out), int(z_out)
        self.out_r, self.out_a, self.out_shift = qsim.add_multipliers(
            self.s_g / np.float64(self.s_out), np.float64(s_a) / np.float64(self.s_out))


def quantize_spectrum(spec, p):
    """int32 spectrum -> int8 per band (symmetric, [-127, 127])."""
    bm = np.concatenate([p.bmap, p.bmap], axis=1)[:, :, None]
    m = p.q_mult[bm, 0]
    n = p.q_mult[bm, 1]
    v = _rshift(spec.astype(np.int64) * m, n)
    return np.clip(v, -p.qmax, p.qmax).astype(np.int8 if p.qmax == 127 else np.int16)


def mid_conv(qs, p):
    """int8 spectrum [H, 2Wf, cin] -> int32 inverse input [H, 2Wf, cout]: per band int8 1x1
    conv (int32 accumulator with the band's bias), PReLU fused into the per band requant."""
    bm = np.concatenate([p.bmap, p.bmap], axis=1)
    acc = qs.astype(np.int64) @ p.w_q.astype(np.int64).T + p.bias_q[bm]
    assert np.abs(acc).max(initial=0) < 2**31
    neg = acc < 0
    gm = p.g_mult[bm]  # [H, 2Wf, 4, cout]
    m = np.where(neg, gm[:, :, 2, :], gm[:, :, 0, :])
    n = np.where(neg, gm[:, :, 3, :], gm[:, :, 1, :])
    g = _rshift(acc * m, n)
    return np.clip(g, -INV_LIMIT, INV_LIMIT).astype(np.int32)


def requant_out(r, a_q, p):
    """int8 (r + a) from the inverse's int32 output and the block's int8 input."""
    s = (r.astype(np.int64) * p.out_r + (a_q.astype(np.int64) - p.z_a) * p.out_a)
    return np.clip(_rshift(s, p.out_shift) + p.z_out, -128, 127).astype(np.int8)


def spectral_block(a_q, p):
    """The whole integer path: (int32 spectrum, int32 inverse input, int32 r, int8 r + a)."""
    spec = forward(a_q, p.z_a)
    g = mid_conv(quantize_spectrum(spec, p), p)
    r = inverse(g)
    return spec, g, r, requant_out(r, a_q, p)
