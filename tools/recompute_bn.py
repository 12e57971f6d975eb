#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Recomputes every BatchNorm's running statistics of a model file over training frames.

    recompute_bn.py MODEL.safetensors --data SCENES --out OUT.safetensors [--batches N]

Why: the running statistics a training run leaves behind are an exponential average over
its last few hundred small batches, taken with the W-conv dropouts active. At inference the
dropouts are off, so the variances after them are smaller than the stored ones, and the
average itself drifts with the weights. Depth, an absolute output, is what suffers (on the
demo model: held-out δ1 0.82-0.86 before, 0.94 after). Here the network runs in inference
mode (no dropout) with only the BatchNorm layers collecting statistics, as a plain mean over
N batches of 8 frames (momentum None); nothing else changes.
"""

import argparse
import json
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fredsnet import export, safetensors_io, scenes  # noqa: E402


def batchnorms(model):
    return [m for m in model.modules() if isinstance(m, torch.nn.modules.batchnorm._BatchNorm)]


def recompute(model, data, batches: int, batch: int = 8, seed: int = 7):
    """Replaces the running statistics of every BatchNorm of `model` (in place)."""
    bns = batchnorms(model)
    for m in bns:
        m.reset_running_stats()
        m.momentum = None  # cumulative average over the batches below
    model.eval()
    for m in bns:
        m.train()
    rng = np.random.default_rng(seed)
    n = min(batch, len(data))
    with torch.no_grad():
        for _ in range(batches):
            idx = np.sort(rng.choice(len(data), n, replace=False))
            rgb = torch.from_numpy(data.rgb[idx]).permute(0, 3, 1, 2).float() / 255.0
            model(rgb)
    model.eval()
    return len(bns)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    p.add_argument("model")
    p.add_argument("--data", required=True, help="scenegen folder (training frames)")
    p.add_argument("--out", required=True)
    p.add_argument("--batches", type=int, default=100)
    p.add_argument("--threads", type=int, default=1)
    args = p.parse_args(argv)
    if args.batches < 1:
        p.error("--batches must be at least 1")
    torch.set_num_threads(args.threads)
    model = export.load_model(args.model)
    data = scenes.SceneSet(args.data)
    if data.size != (model.cfg.input_h, model.cfg.input_w):
        sys.exit("recompute_bn: %s has %dx%d frames, the model's input is %dx%d" %
                 (args.data, data.size[1], data.size[0], model.cfg.input_w, model.cfg.input_h))
    n = recompute(model, data, args.batches)
    _, meta = safetensors_io.load(args.model)
    prov = json.loads(meta.get(export.PROVENANCE_KEY, "{}"))
    prov["batchnorm"] = ("running statistics recomputed over %d batches of %s in inference mode "
                         "(tools/recompute_bn.py)" % (args.batches, os.path.normpath(args.data)))
    tensors = export.export(model, args.out, prov)
    print("recompute_bn: %d BatchNorm layers over %d batches; wrote %s (%d tensors)" %
          (n, args.batches, args.out, tensors))


if __name__ == "__main__":
    main(sys.argv[1:])
