#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Post-training int8 quantisation of a FreDSNet weight file (docs/QUANTISATION.md).

    /usr/bin/python3 tools/quantize.py MODEL.safetensors --calib DIR --out MODEL_INT8.safetensors
        [--limit N] [--range minmax|mean] [--panonav build/bin/panonav] [--ranges RANGES.json]
        [--qat-steps N [--qat-data DIR] [--qat-lr LR] [--qat-batch B]
         [--qat-select DIR] [--qat-select-every K] [--qat-fp32-out FP32.safetensors]
         [--qat-float-requant]]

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

5. Quantisation-aware training (--qat-steps N > 0; fredsnet/qat.py): before the export, the
   fp32 weights are fine-tuned for N steps on training frames (--qat-data, default --calib)
   through a simulation of the int8 graph: the activation parameters of step 2 (fixed, not
   learned), every int8 tensor fake-quantised with the engine's integer arithmetic and
   rounding (--qat-float-requant: the convolutions requantised in float32), weights and biases
   folded and quantised as in step 3 (BatchNorm statistics frozen), Spectra as the float
   island, the depth head as --depth-head says; straight-through gradients; the paper's joint
   loss against ground truth; AdamW, cosine learning rate. With --qat-select DIR, every K steps
   (and at step 0) the int8 file of the current weights is run by `panonav eval` on DIR and
   the step whose worst budget (MRE +3 %, sector median +2 cm, mIoU -1 point against the input
   model's fp32 figures on DIR) is smallest is kept. The chosen weights are then exported as in
   steps 3-4 with the same ranges (a scale that step 3 would now widen is reported).
"""

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fredsnet import qsim, safetensors_io  # noqa: E402

BN_EPS = 1e-5
PROVENANCE_KEY = "panonav.provenance"  # as fredsnet.export (which needs torch)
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


def eval_engine(panonav, model, scenes, threads, limit=0):
    """`panonav eval MODEL SCENES --json`, parsed."""
    cmd = [panonav, "eval", model, scenes, "--json", "--threads", str(threads)]
    if limit:
        cmd += ["--limit", str(limit)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def budget_score(r, ref):
    """The worst of the three int8 budgets used, as a fraction (1.0 = on a budget): depth MRE
    +3 % relative, sector error median +2 cm, mIoU 1 point below the fp32 reference."""
    return max((r["mre"] / ref["mre"] - 1.0) / 0.03,
               (r["sector_err_median_m"] - ref["sector_err_median_m"]) / 0.02,
               (ref["miou"] - r["miou"]) / 0.01)


def run_qat(args, tensors, meta, ranges):
    """Quantisation-aware fine-tuning (fredsnet.qat), then the int8 export of its weights with
    the same ranges. Returns (int8 tensors, metadata)."""
    import torch
    from fredsnet import export, qat, scenes

    torch.set_num_threads(args.threads)
    _, q_meta = quantize(tensors, meta, ranges, args.range, args.depth_head)
    acts = qat.activation_table(json.loads(q_meta["panonav"])["quantisation"]["activations"])
    model = export.load_model(args.model)
    net = qat.QatNet(model, acts, ranges["convs"], args.depth_head,
                     exact=not args.qat_float_requant)
    data = scenes.SceneSet(args.qat_data or args.calib)
    if data.size != (model.cfg.input_h, model.cfg.input_w):
        raise SystemExit("quantize: %s has %dx%d frames, the model's input is %dx%d"
                         % (data.folder, data.size[1], data.size[0], model.cfg.input_w,
                            model.cfg.input_h))

    def current():
        t = dict(tensors)
        t.update(export.export_arrays(model))
        return t

    select = None
    if args.qat_select:
        ref = eval_engine(args.panonav, args.model, args.qat_select, args.threads)
        print("quantize: fp32 on %s: MRE %.4f mIoU %.4f sector median %.3f m"
              % (args.qat_select, ref["mre"], ref["miou"], ref["sector_err_median_m"]),
              flush=True)
        fd, tmp = tempfile.mkstemp(suffix=".safetensors", prefix="panonav_qat_")
        os.close(fd)

        def select(step):
            out, m = quantize(current(), meta, ranges, args.range, args.depth_head)
            safetensors_io.save(tmp, out, m)
            r = eval_engine(args.panonav, tmp, args.qat_select, args.threads)
            score = budget_score(r, ref)
            print("quantize: step %d int8 on %s: MRE %.4f mIoU %.4f sector median %.3f m, "
                  "budget score %.3f" % (step, args.qat_select, r["mre"], r["miou"],
                                         r["sector_err_median_m"], score), flush=True)
            return score

    try:
        step, score, _ = qat.finetune(
            net, data, args.qat_steps, lr=args.qat_lr, batch=args.qat_batch,
            seed=args.qat_seed, select=select, select_every=args.qat_select_every,
            log=lambda s: print(s, flush=True))
    finally:
        if args.qat_select:
            os.unlink(tmp)
    if args.qat_select:
        print("quantize: chose step %d (budget score %.3f)" % (step, score), flush=True)
    if args.qat_fp32_out:
        export.export(model, args.qat_fp32_out)
    out, new_meta = quantize(current(), meta, ranges, args.range, args.depth_head)
    final = json.loads(new_meta["panonav"])["quantisation"]["activations"]
    widened = [k for k, v in final.items()
               if (np.float32(v["scale"]), v["zero_point"]) != (np.float32(acts[k][0]), acts[k][1])]
    if widened:
        # The fine-tuned weights needed a wider output scale somewhere: the file then differs
        # from what was trained against there.
        print("quantize: warning: scales widened after QAT: %s" % ", ".join(widened))
    return out, new_meta


def provenance(args, meta, ranges) -> dict:
    """The fp32 file's provenance, plus what this quantisation did (docs/MODEL_FORMAT.md)."""
    doc = json.loads(meta[PROVENANCE_KEY]) if PROVENANCE_KEY in meta else {}
    with open(args.model, "rb") as f:
        parent = hashlib.sha256(f.read()).hexdigest()
    calib = args.calib or args.ranges
    doc.update({
        "parent": "%s (sha256 %s)" % (os.path.basename(args.model), parent),
        "quantisation": "post-training int8: per-channel weights, per-tensor activations from "
                        "%s ranges over %s calibration frames (%s), depth head %s, spectral "
                        "float islands%s" % (args.range, ranges.get("frames", "?"),
                                             os.path.basename(os.path.normpath(calib)),
                                             args.depth_head,
                                             ", %d QAT steps" % args.qat_steps
                                             if args.qat_steps else ""),
        "tool": "tools/quantize.py --range %s --depth-head %s" % (args.range, args.depth_head),
    })
    return doc


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model")
    ap.add_argument("--calib", help="scenegen folder of calibration frames")
    ap.add_argument("--out", required=True)
    ap.add_argument("--limit", type=int, default=0, help="calibrate on the first N scenes")
    ap.add_argument("--range", choices=("minmax", "mean", "p999", "p9999"), default="minmax")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--panonav", default=os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "bin", "panonav"))
    ap.add_argument("--ranges", help="use this `panonav calibrate` output instead of running it")
    ap.add_argument("--depth-head", choices=("int8", "float"), default="float",
                    help="float: the depth head's full-resolution sum and output conv in fp32")
    ap.add_argument("--qat-steps", type=int, default=0,
                    help="quantisation-aware fine-tuning steps before the export (0: none)")
    ap.add_argument("--qat-data", help="training frames for QAT (default: --calib)")
    ap.add_argument("--qat-lr", type=float, default=1e-4)
    ap.add_argument("--qat-batch", type=int, default=8)
    ap.add_argument("--qat-seed", type=int, default=1)
    ap.add_argument("--qat-select", help="scenegen folder on which to choose the QAT step "
                    "(the int8 engine's budgets against the fp32 model)")
    ap.add_argument("--qat-select-every", type=int, default=50)
    ap.add_argument("--qat-fp32-out", help="also write the fine-tuned fp32 weights here")
    ap.add_argument("--qat-float-requant", action="store_true",
                    help="simulate the convolutions' requantisation in float32 instead of the "
                    "engine's integer arithmetic (fredsnet/qat.py, exact=False)")
    args = ap.parse_args(argv)
    if args.qat_steps < 0:
        ap.error("--qat-steps must be >= 0")
    if args.ranges:
        with open(args.ranges) as f:
            ranges = json.load(f)
    elif args.calib:
        ranges = calibrate(args.panonav, args.model, args.calib, args.limit, args.threads)
    else:
        ap.error("give --calib DIR (or --ranges FILE)")
    if args.qat_steps and not (args.qat_data or args.calib):
        ap.error("--qat-steps needs training frames: --qat-data DIR (or --calib DIR)")
    tensors, meta = safetensors_io.load(args.model)
    if args.qat_steps:
        out, new_meta = run_qat(args, tensors, meta, ranges)
    else:
        out, new_meta = quantize(tensors, meta, ranges, args.range, args.depth_head)
    new_meta[PROVENANCE_KEY] = json.dumps(provenance(args, meta, ranges), sort_keys=True)
    safetensors_io.save(args.out, out, new_meta)
    print("wrote %s: %d tensors, %d activations (%s ranges over %s frames%s)"
          % (args.out, len(out), len(ranges["activations"]), args.range,
             ranges.get("frames", "?"),
             ", %d QAT steps" % args.qat_steps if args.qat_steps else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
