# SPDX-License-Identifier: Apache-2.0
"""The spectral path study (docs/QUANTISATION.md, "The spectral path: float island vs
integer"): real inputs of every Spectra block of a model, and the SQNR against fp32 of

- the float island: int8 input dequantised, fp32 rfft2 / midConv / irfft2, r + a requantised;
- the integer path (fredsnet.qfft, bit-exact with src/fft/fixed_rfft2.cpp and spectral_s8.cpp)
  with per band int8 spectrum scales calibrated from data, for several band layouts;
- the naive integer path: the same with one int8 scale for the whole spectrum.

All paths share the block input's int8 parameters and the output's, calibrated (min/max) on
frames disjoint from the evaluated ones."""

import numpy as np
import torch

from . import qfft, qsim
from .blocks import Spectra

BAND_KINDS = ("octave", "rows", "cols", "single")


def spectra_modules(model):
    """[(name, Spectra module)] in forward order of definition."""
    return [(n, m) for n, m in model.named_modules() if isinstance(m, Spectra)]


def fold_mid(s: Spectra):
    """midConv with its BN folded: (w [m, m] float32, b [m] float32, PReLU slopes [m])."""
    conv, bn = s.midConv[0], s.midConv[1]
    k = (bn.weight / torch.sqrt(bn.running_var + bn.eps)).detach().double()
    w = conv.weight.detach().double()[:, :, 0, 0] * k[:, None]
    b = (conv.bias.detach().double() - bn.running_mean.double()) * k + bn.bias.detach().double()
    return (w.numpy().astype(np.float32), b.numpy().astype(np.float32),
            s.AF2.weight.detach().numpy().astype(np.float32))


def capture_inputs(model, rgb):
    """{name: a as float32 [H, W, m]}: the AF1 output of every Spectra block for one frame."""
    out = {}
    hooks = []
    for name, s in spectra_modules(model):
        def hook(_mod, _inp, res, name=name):
            out[name] = res[0].detach().permute(1, 2, 0).contiguous().numpy()
        hooks.append(s.AF1.register_forward_hook(hook))
    with torch.no_grad():
        model(torch.from_numpy(rgb).permute(2, 0, 1)[None].float() / 255.0)
    for h in hooks:
        h.remove()
    return out


def float_block(s: Spectra, a):
    """fp32 r = irfft2(midConv(rfft2(a))) exactly as the reference module computes it."""
    with torch.no_grad():
        t = torch.from_numpy(np.ascontiguousarray(a)).permute(2, 0, 1)[None]
        spec = torch.fft.rfft2(t)
        half = spec.shape[-1]
        g = torch.cat([spec.real, spec.imag], dim=-1)
        g = s.AF2(s.midConv[1](s.midConv[0](g)))
        r = torch.fft.irfft2(torch.complex(g[..., :half], g[..., half:]), s=t.shape[-2:])
        return r[0].permute(1, 2, 0).numpy()


class Stat:
    def __init__(self):
        self.sig = 0.0
        self.err = 0.0

    def add(self, ref, got):
        ref = np.asarray(ref, dtype=np.float64)
        self.sig += float(np.sum(ref * ref))
        self.err += float(np.sum((np.asarray(got, dtype=np.float64) - ref) ** 2))

    def db(self):
        return float("inf") if self.err == 0 else 10.0 * np.log10(self.sig / self.err)


class BlockCalibration:
    """Running ranges of one block over the calibration frames."""

    def __init__(self):
        self.a_lo = self.a_hi = self.t_lo = self.t_hi = 0.0
        self.a_frames = []

    def add(self, a, r):
        t = r + a
        self.a_lo, self.a_hi = min(self.a_lo, a.min()), max(self.a_hi, a.max())
        self.t_lo, self.t_hi = min(self.t_lo, t.min()), max(self.t_hi, t.max())
        self.a_frames.append(a)


def build_params(s: Spectra, cal: BlockCalibration, kind: str):
    """(s_a, z_a, SpectralParams) for one band layout, band scales = calibrated max / 127."""
    s_a, z_a = qsim.activation_params(cal.a_lo, cal.a_hi)
    s_o, z_o = qsim.activation_params(cal.t_lo, cal.t_hi)
    h, w, _ = cal.a_frames[0].shape
    bmap = qfft.band_map(h, w, kind)
    amax = np.zeros(qfft.num_bands(bmap), dtype=np.int64)
    for a in cal.a_frames:
        amax = np.maximum(amax, qfft.band_absmax(qfft.forward(qsim.quantize(a, s_a, z_a), z_a), bmap))
    s_x = np.float64(s_a) / float(1 << qfft.frac_bits(h, w))
    scales = (amax * s_x / 127.0).astype(np.float32)
    wm, bm, sl = fold_mid(s)
    return s_a, z_a, qfft.SpectralParams(h, w, wm, bm, sl, s_a, z_a, scales, s_o, z_o, bmap)


def evaluate(model, frames_cal, frames_eval, kinds=BAND_KINDS, log=None):
    """Per block: {name, shape, sqnr: {path: (r dB, out dB)}} over frames_eval."""
    mods = dict(spectra_modules(model))
    cals = {n: BlockCalibration() for n in mods}
    for rgb in frames_cal:
        for name, a in capture_inputs(model, rgb).items():
            cals[name].add(a, float_block(mods[name], a))
    params = {}
    for name, s in mods.items():
        params[name] = {k: build_params(s, cals[name], k) for k in kinds}
    stats = {n: {p: (Stat(), Stat()) for p in ("island",) + tuple(kinds)} for n in mods}
    for i, rgb in enumerate(frames_eval):
        for name, a in capture_inputs(model, rgb).items():
            s = mods[name]
            r_ref = float_block(s, a)
            t_ref = r_ref + a
            s_a, z_a, p0 = params[name][kinds[0]]
            a_q = qsim.quantize(a, s_a, z_a)
            a_d = qsim.dequantize(a_q, s_a, z_a)
            r_isl = float_block(s, a_d)
            out_isl = qsim.quantize(r_isl + a_d, p0.s_out, p0.z_out)
            st = stats[name]["island"]
            st[0].add(r_ref, r_isl)
            st[1].add(t_ref, qsim.dequantize(out_isl, p0.s_out, p0.z_out))
            for k in kinds:
                p = params[name][k][2]
                _, _, r_int, out = qfft.spectral_block(a_q, p)
                st = stats[name][k]
                st[0].add(r_ref, r_int.astype(np.float64) * p.s_g)
                st[1].add(t_ref, qsim.dequantize(out, p.s_out, p.z_out))
        if log:
            log("frame %d/%d" % (i + 1, len(frames_eval)))
    result = []
    for name in mods:
        h, w, m = cals[name].a_frames[0].shape
        result.append({"name": name, "h": h, "w": w, "m": m,
                       "frac_bits": qfft.frac_bits(h, w),
                       "bands": qfft.num_bands(params[name][kinds[0]][2].bmap),
                       "sqnr": {p: (v[0].db(), v[1].db()) for p, v in stats[name].items()}})
    return result
