# SPDX-License-Identifier: Apache-2.0
"""The spectral path study (docs/QUANTISATION.md, "The spectral path: float island vs
integer"): real inputs of every Spectra block of a model, and the SQNR against fp32 of

- the float island: int8 input dequantised, fp32 rfft2 / midConv / irfft2, r + a requantised;
- the integer path (fredsnet.qfft, bit-exact with tools/spectral_study/fixed_rfft2.cpp and spectral_s8.cpp)
  with per band int8 spectrum scales calibrated from data, for several band layouts;
- the naive integer path: the same with one int8 scale for the whole spectrum.

All paths share the block input's int8 parameters and the output's, calibrated (min/max) on
frames disjoint from the evaluated ones."""

import numpy as np
import torch

from . import qfft, qsim
from .blocks import Spectra

# A band layout (fredsnet.qfft.band_map), '16' for an int16 spectrum (the model only; the
# engine's kernel is int8), ':H:D' for explicit headrooms (every band, the DC band).
BAND_KINDS = ("octave", "octave:1:1", "rows", "cols", "single", "single:1:1", "octave16")
# Calibration rule of the band scales: headroom x the calibrated max / 127, more for the band
# holding DC (one bin per channel, so its calibrated max is the least reliable, and clipping it
# shifts the whole block output).
HEADROOM = 1.25
DC_HEADROOM = 2.0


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
        model(torch.from_numpy(rgb.copy()).permute(2, 0, 1)[None].float() / 255.0)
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
        self.r_sq = self.a_sq = 0.0
        self.n = 0

    def add(self, a, r):
        t = r + a
        self.r_sq += float(np.sum(r.astype(np.float64) ** 2))
        self.a_sq += float(np.sum(a.astype(np.float64) ** 2))
        self.n += r.size
        self.a_lo, self.a_hi = min(self.a_lo, a.min()), max(self.a_hi, a.max())
        self.t_lo, self.t_hi = min(self.t_lo, t.min()), max(self.t_hi, t.max())
        self.a_frames.append(a)


def build_params(s: Spectra, cal: BlockCalibration, kind: str, headroom: float = 1.0,
                 spectrum_bits: int = 8, dc_headroom: float = 1.0):
    """(s_a, z_a, SpectralParams) for one band layout, band scales = headroom * calibrated max
    / 127."""
    s_a, z_a = qsim.activation_params(cal.a_lo, cal.a_hi)
    s_o, z_o = qsim.activation_params(cal.t_lo, cal.t_hi)
    h, w, _ = cal.a_frames[0].shape
    bmap = qfft.band_map(h, w, kind)
    amax = np.zeros(qfft.num_bands(bmap), dtype=np.int64)
    for a in cal.a_frames:
        amax = np.maximum(amax, qfft.band_absmax(qfft.forward(qsim.quantize(a, s_a, z_a), z_a), bmap))
    s_x = np.float64(s_a) / float(1 << qfft.frac_bits(h, w))
    qmax = 127.0 if spectrum_bits == 8 else 32767.0
    room = np.full(len(amax), headroom)
    room[bmap[0, 0]] = max(headroom, dc_headroom)
    scales = (amax * s_x * room / qmax).astype(np.float32)
    wm, bm, sl = fold_mid(s)
    return s_a, z_a, qfft.SpectralParams(h, w, wm, bm, sl, s_a, z_a, scales, s_o, z_o, bmap,
                                         spectrum_bits)


def _params_for(s, cal, kind, headroom, dc_headroom):
    """kind: a band layout, then optionally '16' (int16 spectrum), then optionally ':H' (the
    headroom of every band) and ':D' (of the band holding DC), e.g. 'octave16:1:2'."""
    parts = kind.split(":")
    name = parts[0]
    bits = 16 if name.endswith("16") else 8
    if bits == 16:
        name = name[:-2]
    room = float(parts[1]) if len(parts) > 1 else headroom
    dc = float(parts[2]) if len(parts) > 2 else (dc_headroom if len(parts) == 1 else room)
    return build_params(s, cal, name, room, bits, dc)


def evaluate(model, frames_cal, frames_eval, kinds=BAND_KINDS, log=None, headroom=HEADROOM,
             dc_headroom=DC_HEADROOM):
    """Per block: {name, shape, sqnr: {path: (r dB, out dB)}} over frames_eval."""
    mods = dict(spectra_modules(model))
    cals = {n: BlockCalibration() for n in mods}
    for rgb in frames_cal:
        for name, a in capture_inputs(model, rgb).items():
            cals[name].add(a, float_block(mods[name], a))
    params = {}
    for name, s in mods.items():
        params[name] = {k: _params_for(s, cals[name], k, headroom, dc_headroom) for k in kinds}
    # Per path: r vs fp32, t vs fp32, t's error against the power of r, r vs the island's r
    # (the error the integer arithmetic adds to the input quantisation's).
    stats = {n: {p: (Stat(), Stat(), Stat(), Stat()) for p in ("island",) + tuple(kinds)}
             for n in mods}
    # The forward transform's own arithmetic: int32 (the engine's) and the int16 alternative
    # against the float64 DFT of the same int8 input.
    fwd = {n: {"int32": Stat(), "int16": Stat()} for n in mods}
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
            t_isl = qsim.dequantize(out_isl, p0.s_out, p0.z_out)
            st[1].add(t_ref, t_isl)
            st[2].sig += float(np.sum(r_ref.astype(np.float64) ** 2))
            st[2].err += float(np.sum((t_isl - t_ref.astype(np.float64)) ** 2))
            h, w, _ = a.shape
            exact = np.fft.rfft2(a_q.astype(np.float64) - z_a, axes=(0, 1))
            exact = np.concatenate([exact.real, exact.imag], axis=1)
            fwd[name]["int32"].add(exact, qfft.forward(a_q, z_a) / float(1 << qfft.frac_bits(h, w)))
            fwd[name]["int16"].add(exact, qfft.forward_int16(a_q, z_a) * (h * w / 64.0))
            for k in kinds:
                p = params[name][k][2]
                _, _, r_int, out = qfft.spectral_block(a_q, p)
                st = stats[name][k]
                st[0].add(r_ref, r_int.astype(np.float64) * p.s_g)
                st[3].add(r_isl, r_int.astype(np.float64) * p.s_g)
                t_int = qsim.dequantize(out, p.s_out, p.z_out)
                st[1].add(t_ref, t_int)
                st[2].sig += float(np.sum(r_ref.astype(np.float64) ** 2))
                st[2].err += float(np.sum((t_int - t_ref.astype(np.float64)) ** 2))
        if log:
            log("frame %d/%d" % (i + 1, len(frames_eval)))
    result = []
    for name in mods:
        h, w, m = cals[name].a_frames[0].shape
        result.append({"name": name, "h": h, "w": w, "m": m,
                       "frac_bits": qfft.frac_bits(h, w),
                       "bands": qfft.num_bands(params[name][kinds[0]][2].bmap),
                       "sqnr": {p: (v[0].db(), v[1].db(), v[2].db(), v[3].db())
                                for p, v in stats[name].items()},
                       "forward_sqnr": {k: v.db() for k, v in fwd[name].items()},
                       "rms_r": float(np.sqrt(cals[name].r_sq / cals[name].n)),
                       "rms_a": float(np.sqrt(cals[name].a_sq / cals[name].n))})
    return result, params


PATHS = ("fp32", "island", "island_r", "octave", "octave_r", "single")


def _block_path(s: Spectra, params, path, x):
    """Spectra.forward with its middle (a -> outConv input) replaced by `path`."""
    a_t = s.AF1(s.inConv[1](s.inConv[0](x)))
    a = a_t[0].permute(1, 2, 0).detach().numpy()
    s_a, z_a, p0 = params["octave"]
    a_q = qsim.quantize(a, s_a, z_a)
    a_d = qsim.dequantize(a_q, s_a, z_a)
    if path.startswith("island"):
        t = float_block(s, a_d) + a_d
        if path == "island":
            t = qsim.dequantize(qsim.quantize(t, p0.s_out, p0.z_out), p0.s_out, p0.z_out)
    else:
        p = params["octave" if path.startswith("octave") else "single"][2]
        _, _, r_int, out = qfft.spectral_block(a_q, p)
        if path.endswith("_r"):
            t = (r_int.astype(np.float64) * p.s_g + a_d).astype(np.float32)
        else:
            t = qsim.dequantize(out, p.s_out, p.z_out)
    t = torch.from_numpy(np.ascontiguousarray(t, dtype=np.float32)).permute(2, 0, 1)[None]
    return s.outConv(t)


def end_to_end(model, params, frames, gts, paths=PATHS, num_classes=14, floor_class=9):
    """Network outputs with every Spectra block on `path` (all else fp32): per path the
    metrics against ground truth (fredsnet.metrics) and against the fp32 outputs (depth SQNR,
    label agreement)."""
    from .metrics import Metrics
    mods = dict(spectra_modules(model))
    out = {}
    ref = []
    for path in paths:
        saved = {}
        if path != "fp32":
            for name, s in mods.items():
                saved[name] = s.forward
                s.forward = (lambda x, s=s, name=name: _block_path(s, params[name], path, x))
        met = Metrics(num_classes, floor_class)
        dsig = derr = 0.0
        agree = total = 0
        try:
            for i, rgb in enumerate(frames):
                with torch.no_grad():
                    depth, logits = model(torch.from_numpy(rgb.copy()).permute(2, 0, 1)[None].float()
                                          / 255.0)
                d = depth[0, 0].numpy().astype(np.float64)
                lab = logits[0].argmax(0).numpy()
                if path == "fp32":
                    ref.append((d, lab))
                d0, l0 = ref[i]
                dsig += float(np.sum(d0 * d0))
                derr += float(np.sum((d - d0) ** 2))
                agree += int(np.sum(lab == l0))
                total += lab.size
                met.add_frame(d, gts[i][0], lab, gts[i][1])
        finally:
            for name, fwd in saved.items():
                mods[name].forward = fwd
        r = met.result()
        out[path] = {"mre": r["mre"], "delta1": r["delta1"], "miou": r["miou"],
                     "floor_iou": r["floor_iou"],
                     "depth_sqnr_db": float("inf") if derr == 0 else 10 * np.log10(dsig / derr),
                     "label_agreement": agree / total}
    return out
