#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Post-training int8 quantisation of a FreDSNet weight file (docs/QUANTISATION.md).

    /usr/bin/python3 tools/quantize.py MODEL.safetensors --calib DIR --out MODEL_INT8.safetensors
        [--limit N] [--range minmax|mean] [--panonav build/panonav] [--ranges RANGES.json]

1. Calibration: `panonav calibrate MODEL DIR` runs the fp32 model as the engine's calibration
   graph (the int8 graph's operators in fp32) over the scenes of DIR and writes the range of
   every tensor the int8 graph quantises, keyed by the engine's tensor names, plus, for every
   int8 convolution, which fp32 tensors make it (weight, bias, BatchNorm, input and output
   activation). The engine is thus the single source of the tensor names and the folding
   rules; this script does not re-derive the graph. (--ranges reuses such a file.)
2. Activation parameters: qsim.activation_params over each tensor's range: "minmax" (the
   extremes over all frames), "mean" (per-frame minimum and maximum averaged over frames),
   "p999" / "p9999" (per-frame 0.1/99.9 % or 0.01/99.99 % quantiles averaged over frames).
   The network's two outputs always keep their full range (OUTPUTS).
3. Weights: every BatchNorm folded into its convolution(s) as the engine folds it (in float64,
   rounded to float32), weights symmetric per output channel (qsim.quantize_weights; the convs
   of one group, FastFC's conv_ll and conv_gl, share one scale per output channel), biases
   int32 at s_in * s_w (qsim.quantize_bias). If a requantisation factor s_in * s_w[c] / s_out
   (times |slope| for PReLU) would reach 1, s_out is widened until it is below 1.
4. Export: the int8 layout of docs/MODEL_FORMAT.md, "int8 models"; the spectral convolutions of
   the float islands keep their fp32 tensors.

Quantisation-aware training is not implemented (--qat-steps is refused, not ignored).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fredsnet import qsim, safetensors_io  # noqa: E402

BN_EPS = 1e-5
BN_FIELDS = (".weight", ".bias", ".running_mean", ".running_var")


def bn_affine(tensors, prefix):
    """(scale, shift) in float64, as WeightReader::batch_norm_affine."""
    g = tensors[prefix + ".weight"].astype(np.float64)
    beta = tensors[prefix + ".bias"].astype(np.float64)
    mean = tensors[prefix + ".running_mean"].astype(np.float64)
    var = tensors[prefix + ".running_var"].astype(np.float64)
    if np.any(~(var >= 0)):
        raise ValueError("%s.running_var is negative or NaN" % prefix)
    scale = g / np.sqrt(var + BN_EPS)
    return scale, beta - mean * scale


def folded(tensors, conv):
    """The fp32 (weight OIHW, bias) of one conv entry with its BatchNorm folded, rounded to
    float32 the way WeightReader::scale_conv rounds."""
    w = tensors[conv["store"] + ".weight"].astype(np.float32)
    out = w.shape[0]
    b = (tensors[conv["bias"]].astype(np.float32) if conv["bias"]
         else np.zeros(out, dtype=np.float32))
    if conv["bn"]:
        scale, shift = bn_affine(tensors, conv["bn"])
        shape = (-1,) + (1,) * (w.ndim - 1)
        w = (w.astype(np.float64) * scale.reshape(shape)).astype(np.float32)
        b64 = b.astype(np.float64) * scale
        if not conv["bn_scale_only"]:
            b64 = b64 + shift
        b = b64.astype(np.float32)
    return w, b


# The network's outputs keep their full observed range whatever --range says: clipping the
# depth output clips every far obstacle (measured: docs/QUANTISATION.md, "Calibration").
OUTPUTS = ("DepthEstimator.outDepthConv", "SemanticSegmentator.outSemanticConv")


def activation_table(ranges, mode):
    acts = {}
    for name, r in ranges["activations"].items():
        if mode == "minmax" or name in OUTPUTS:
            lo, hi = r["min"], r["max"]
        elif mode == "mean":
            lo, hi = r["mean_min"], r["mean_max"]
        else:  # p999, p9999: per-frame quantiles averaged over the frames
            lo, hi = r[mode + "_lo"], r[mode + "_hi"]
        scale, zp = qsim.activation_params(lo, hi)
        acts[name] = [np.float32(scale), int(zp)]
    return acts


def widen(acts, name, need):
    """Makes acts[name]'s scale at least `need` (float32), keeping real 0 representable."""
    scale, zp = acts[name]
    if scale >= need:
        return
    lo = float(np.float32(scale) * np.float32(-128 - zp))
    hi = float(np.float32(scale) * np.float32(127 - zp))
    f = float(need) / float(scale) * 1.0001
    acts[name] = list(qsim.activation_params(lo * f, hi * f))
    acts[name][0] = np.float32(acts[name][0])


def quantize(tensors, meta, ranges, mode="minmax", depth_head="int8"):
    """Returns (int8 tensors, metadata) from fp32 tensors and a calibration document."""
    acts = activation_table(ranges, mode)
    convs = ranges["convs"]
    weights = {}  # store -> (w, b) folded
    for c in convs:
        for key in ("input", "output"):
            if c[key] not in acts:
                raise ValueError("conv %s: activation %r missing from the calibration ranges"
                                 % (c["store"], c[key]))
        weights[c["store"]] = folded(tensors, c)

    # Per-channel weight scales, shared inside a group.
    wscale = {}
    groups = {}
    for c in convs:
        groups.setdefault(c["group"] or c["store"], []).append(c["store"])
    for members in groups.values():
        s = np.maximum.reduce([qsim.weight_scales(weights[m][0]) for m in members])
        for m in members:
            wscale[m] = s.astype(np.float32)

    # Requantisation factors below 1: widen an output scale where needed.
    for c in convs:
        s_in = np.float64(acts[c["input"]][0])
        factor = s_in * wscale[c["store"]].astype(np.float64)
        if c["prelu"]:
            factor = factor * np.maximum(1.0, np.abs(tensors[c["prelu"]].astype(np.float64)))
        need = np.float32(factor.max() * 1.0001)
        widen(acts, c["output"], need)

    out = {}
    consumed = set()
    for c in convs:
        st = c["store"]
        w, b = weights[st]
        s = wscale[st]
        shape = (-1,) + (1,) * (w.ndim - 1)
        q = np.clip(qsim.round_half_away(w / s.reshape(shape)), -127, 127).astype(np.int8)
        out[st + ".qweight"] = q
        out[st + ".wscale"] = s
        out[st + ".bias_q"] = qsim.quantize_bias(b, acts[c["input"]][0], s)
        consumed.add(st + ".weight")
        if c["bias"]:
            consumed.add(c["bias"])
        if c["bn"]:
            consumed.update(c["bn"] + f for f in BN_FIELDS)
    for name, t in tensors.items():
        if name not in consumed:
            out[name] = t

    cfg = json.loads(meta["panonav"])
    if cfg.get("precision") != "fp32":
        raise ValueError("the input model must be fp32, found precision %r"
                         % cfg.get("precision"))
    cfg["precision"] = "int8"
    cfg["quantisation"] = {
        "scheme": "panonav.int8", "version": 1, "spectral": "float", "depth_head": depth_head,
        "activations": {name: {"scale": float(v[0]), "zero_point": int(v[1])}
                        for name, v in acts.items()},
    }
    new_meta = dict(meta)
    new_meta["panonav"] = json.dumps(cfg)
    return out, new_meta


def calibrate(panonav, model, calib, limit, threads):
    fd, path = tempfile.mkstemp(suffix=".json", prefix="panonav_ranges_")
    os.close(fd)
    cmd = [panonav, "calibrate", model, calib, "--out", path, "--threads", str(threads)]
    if limit:
        cmd += ["--limit", str(limit)]
    try:
        subprocess.run(cmd, check=True)
        with open(path) as f:
            return json.load(f)
    finally:
        os.unlink(path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model")
    ap.add_argument("--calib", help="scenegen folder of calibration frames")
    ap.add_argument("--out", required=True)
    ap.add_argument("--limit", type=int, default=0, help="calibrate on the first N scenes")
    ap.add_argument("--range", choices=("minmax", "mean", "p999", "p9999"), default="minmax")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--panonav", default=os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "panonav"))
    ap.add_argument("--ranges", help="use this `panonav calibrate` output instead of running it")
    ap.add_argument("--depth-head", choices=("int8", "float"), default="float",
                    help="float: the depth head's full-resolution sum and output conv in fp32")
    ap.add_argument("--qat-steps", type=int, default=0)
    args = ap.parse_args(argv)
    if args.qat_steps:
        ap.error("--qat-steps: quantisation-aware training is not implemented yet")
    if args.ranges:
        with open(args.ranges) as f:
            ranges = json.load(f)
    elif args.calib:
        ranges = calibrate(args.panonav, args.model, args.calib, args.limit, args.threads)
    else:
        ap.error("give --calib DIR (or --ranges FILE)")
    tensors, meta = safetensors_io.load(args.model)
    out, new_meta = quantize(tensors, meta, ranges, args.range, args.depth_head)
    safetensors_io.save(args.out, out, new_meta)
    print("wrote %s: %d tensors, %d activations (%s ranges over %s frames)"
          % (args.out, len(out), len(ranges["activations"]), args.range,
             ranges.get("frames", "?")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
