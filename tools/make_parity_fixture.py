#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Writes a parity fixture for the C++ engine: a random model, an input and the reference
outputs (docs/MODEL_FORMAT.md model file plus .npy arrays).

    make_parity_fixture.py --config tiny18 --seed 1 --out DIR [--dump-intermediates]
"""

import argparse
import os
import sys

import numpy as np
import torch

from fredsnet import configs, export, random_init
from fredsnet.model import FreDSNet
from fredsnet.test_image import smooth_rgb


def build(config: str, seed: int):
    """(model, input HWC float32) for a fixture; deterministic for a given seed."""
    torch.manual_seed(seed)
    cfg = configs.get(config)
    model = FreDSNet(cfg).eval()
    random_init.randomise(model, seed)
    rgb = smooth_rgb(cfg.input_h, cfg.input_w, seed)
    random_init.calibrate(model, to_nchw(rgb))
    return model, rgb


def to_nchw(hwc: np.ndarray) -> torch.Tensor:
    return torch.from_numpy(np.ascontiguousarray(hwc.transpose(2, 0, 1)))[None]


def to_hwc(nchw: torch.Tensor) -> np.ndarray:
    return np.ascontiguousarray(nchw[0].permute(1, 2, 0).numpy(), dtype=np.float32)


def summarise(name: str, a: np.ndarray) -> str:
    return "%-7s %-14s std %9.4f  min %9.4f  max %9.4f" % (
        name, "x".join(map(str, a.shape)), a.std(), a.min(), a.max())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, choices=configs.NAMES)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--dump-intermediates", action="store_true")
    args = ap.parse_args(argv)

    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    model, rgb = build(args.config, args.seed)
    with torch.no_grad():
        depth, logits, named = model(to_nchw(rgb), return_intermediates=True)
    depth = depth[0, 0].numpy().astype(np.float32)
    logits = logits[0].numpy().astype(np.float32)
    # np.argmax takes the first maximal index, as torch.argmax does on ties at 0.
    labels = np.argmax(logits, axis=0).astype(np.uint8)

    os.makedirs(args.out, exist_ok=True)
    n = export.export(model, os.path.join(args.out, "model.safetensors"))
    np.save(os.path.join(args.out, "input.npy"), rgb)
    np.save(os.path.join(args.out, "depth.npy"), depth)
    np.save(os.path.join(args.out, "logits.npy"), logits)
    np.save(os.path.join(args.out, "labels.npy"), labels)

    for name, t in named.items():
        print(summarise(name, to_hwc(t)))
    print(summarise("depth", depth))
    print(summarise("logits", logits))
    counts = np.bincount(labels.ravel(), minlength=model.cfg.num_classes)
    print("labels: %d classes used; pixels per class %s" % ((counts > 0).sum(), counts.tolist()))
    print("depth zeros %.1f%%, logits zeros %.1f%%, %d tensors"
          % (100 * (depth == 0).mean(), 100 * (logits == 0).mean(), n))

    if args.dump_intermediates:
        inter = os.path.join(args.out, "intermediates")
        os.makedirs(inter, exist_ok=True)
        for name, t in named.items():
            np.save(os.path.join(inter, name + ".npy"), to_hwc(t))
    return 0


if __name__ == "__main__":
    sys.exit(main())
