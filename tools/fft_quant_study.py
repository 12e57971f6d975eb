#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""SQNR of every spectral block of a model: float island vs integer path vs naive single-scale
int8 spectrum (tools/fredsnet/spectral_study.py; docs/QUANTISATION.md, "The spectral path").

    fft_quant_study.py [--model models/demo-lite.safetensors] [--frames /work/train/val_lo]
                       [--calib 32] [--eval 32] [--size 256x128] [--json OUT.json]
                       [--dump DIR]

Frames are scenegen *_rgb.png images, resized (bicubic) to --size if they differ; the first
--calib frames calibrate, the next --eval frames are measured. --dump writes the int8-able
real inputs (float32 a) of every block of the first evaluated frame as .npy files.
"""

import argparse
import glob
import json
import os
import sys

import numpy as np
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fredsnet import export, scenes, spectral_study  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_frames(folder, start, count, size):
    paths = sorted(glob.glob(os.path.join(folder, "*_rgb.png")))[start:start + count]
    frames = []
    for p in paths:
        im = Image.open(p).convert("RGB")
        if im.size != size:
            im = im.resize(size, Image.BICUBIC)
        frames.append(np.asarray(im))
    return frames


def read_truth(folder, start, count):
    """[(depth metres, labels)] of the scenes whose rgb read_frames returns (native size)."""
    ids = scenes.scene_ids(folder)[start:start + count]
    out = []
    for sid in ids:
        _, depth, labels = scenes.read_scene(folder, sid)
        out.append((scenes.depth_metres(depth), labels))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", default=os.path.join(REPO, "models", "demo-lite.safetensors"))
    ap.add_argument("--frames", default="/work/train/val_lo")
    ap.add_argument("--calib", type=int, default=32)
    ap.add_argument("--eval", type=int, default=32)
    ap.add_argument("--size", default="256x128")
    ap.add_argument("--json")
    ap.add_argument("--dump")
    ap.add_argument("--e2e", type=int, default=0,
                    help="also run the network end to end on this many evaluated frames with "
                         "every spectral block on each path (needs ground truth at --size)")
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.split("x"))
    model = export.load_model(args.model)
    cal = read_frames(args.frames, 0, args.calib, (w, h))
    ev = read_frames(args.frames, args.calib, args.eval, (w, h))
    if len(cal) < args.calib or len(ev) < args.eval:
        sys.exit("not enough frames in %s" % args.frames)
    if args.dump:
        os.makedirs(args.dump, exist_ok=True)
        for name, a in spectral_study.capture_inputs(model, ev[0]).items():
            np.save(os.path.join(args.dump, name + ".npy"), a)
    res, params = spectral_study.evaluate(model, cal, ev,
                                          log=lambda s: print(s, file=sys.stderr))
    kinds = ("island",) + spectral_study.BAND_KINDS
    print("SQNR dB, %d calibration + %d evaluated frames at %dx%d: r = irfft2 output vs fp32 | "
          "t = int8 outConv input r + a vs fp32 | t error against the power of r"
          % (args.calib, args.eval, w, h))
    print("%-30s %8s %3s %5s %5s " % ("block", "HxW", "m", "bands", "r/a")
          + " ".join("%17s" % k for k in kinds) + "   fwd32  fwd16")
    for b in res:
        cells = " ".join("%5.1f|%5.1f|%5.1f" % b["sqnr"][k][:3] for k in kinds)
        print("%-30s %8s %3d %5d %5.3f %s  %6.1f %6.1f"
              % (b["name"].replace(".block.0.conv_gg", ""), "%dx%d" % (b["h"], b["w"]), b["m"],
                 b["bands"], b["rms_r"] / b["rms_a"], cells, b["forward_sqnr"]["int32"],
                 b["forward_sqnr"]["int16"]))
    e2e = None
    if args.e2e:
        gts = read_truth(args.frames, args.calib, args.e2e)
        e2e = spectral_study.end_to_end(model, params, ev[:args.e2e], gts)
        print("end to end on %d frames, every spectral block on the path, all else fp32:"
              % args.e2e)
        for path, m in e2e.items():
            print("  %-9s MRE %.4f  delta1 %.4f  mIoU %.4f  floor IoU %.4f  depth SQNR %6.1f dB"
                  "  labels equal to fp32 %.4f" % (path, m["mre"], m["delta1"], m["miou"],
                                                   m["floor_iou"], m["depth_sqnr_db"],
                                                   m["label_agreement"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"size": args.size, "calib": args.calib, "eval": args.eval,
                       "blocks": res, "end_to_end": e2e}, f, indent=1)


if __name__ == "__main__":
    main()
