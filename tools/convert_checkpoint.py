#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Converts a FreDSNet PyTorch checkpoint into a panonav model file.

    convert_checkpoint.py IN.pth OUT.safetensors [--input-size HxW] [--config NAME]

Accepted layouts (fredsnet/checkpoint_layout.py): the authors' release ({'args', 'kargs',
'state_dict'}), a bare state_dict, either saved from nn.DataParallel ('module.' names), and
panonav training checkpoints ({'panonav_config', 'model'}). The widths, backbone and class
count are read from the tensors and checked against `kargs`; --config NAME additionally
requires those of a named configuration. Names are checked strictly: any missing,
unexpected or mis-shaped tensor is listed and the conversion fails with exit status 2.
The file records where it came from (metadata `panonav.provenance`).
"""

import argparse
import hashlib
import json
import os
import pickle
import sys

import torch

from fredsnet import checkpoint_layout, checkpoint_reader, configs, export
from fredsnet.model import FreDSNet
from fredsnet.model_config import ModelConfig

EXIT_BAD_INPUT = 2
AUTHORS_INPUT = (256, 512)  # H x W the authors trained and published at


class ConversionError(Exception):
    pass


def parse_size(text: str):
    try:
        h, w = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError("expected HxW, e.g. 256x512, got %r" % text)
    return h, w


def read_checkpoint(path: str, trust_pickle: bool):
    if trust_pickle:
        return torch.load(path, map_location="cpu")
    try:
        return checkpoint_reader.load(path)
    except pickle.UnpicklingError as e:
        raise ConversionError("%s: refused by the restricted reader (%s); if the file "
                              "comes from a source you trust, rerun with --trust-pickle"
                              % (path, e))


def config_and_state(ckpt, size, expect: ModelConfig = None):
    """(ModelConfig, state_dict, layout name, the checkpoint's other fields)."""
    try:
        layout, state, extra = checkpoint_layout.unwrap(ckpt)
        if layout == "panonav":
            cfg = ModelConfig.from_dict(dict(extra["panonav_config"]))
            if size is not None:
                cfg = cfg.replace(input_h=size[0], input_w=size[1])
        else:
            cfg = checkpoint_layout.infer_config(state, size or AUTHORS_INPUT)
            checkpoint_layout.check_kargs(extra.get("kargs"), cfg)
    except checkpoint_layout.LayoutError as e:
        raise ConversionError(str(e))
    if expect is not None:
        widths = ("backbone", "stem_width", "stage_planes", "latent", "decoder_tail",
                  "head_width", "num_classes")
        diff = ["%s %r (--config: %r)" % (k, getattr(cfg, k), getattr(expect, k))
                for k in widths if getattr(cfg, k) != getattr(expect, k)]
        if diff:
            raise ConversionError("checkpoint is not the --config architecture: "
                                  + "; ".join(diff))
    return cfg, state, layout, extra


def check_names(model: FreDSNet, state) -> None:
    expected = model.state_dict()
    missing = [k for k in expected if k not in state]
    unexpected = [k for k in state if k not in expected]
    misshaped = [k for k in expected if k in state
                 and tuple(state[k].shape) != tuple(expected[k].shape)]
    if not (missing or unexpected or misshaped):
        return
    lines = ["checkpoint does not match the FreDSNet structure (%d expected, %d given):"
             % (len(expected), len(state))]
    for k in missing:
        lines.append("  missing:    %s %s" % (k, list(expected[k].shape)))
    for k in unexpected:
        lines.append("  unexpected: %s %s" % (k, list(state[k].shape)))
    for k in misshaped:
        lines.append("  shape:      %s is %s, expected %s"
                     % (k, list(state[k].shape), list(expected[k].shape)))
    raise ConversionError("\n".join(lines))


def sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def plain(value):
    """A JSON-safe copy of checkpoint fields (training arguments may hold any object)."""
    return json.loads(json.dumps(value, default=str))


def provenance(src: str, layout: str, extra: dict) -> dict:
    doc = {"source": "%s (sha256 %s)" % (os.path.basename(src), sha256(src)),
           "tool": "tools/convert_checkpoint.py", "layout": layout}
    if "kargs" in extra:
        doc["kargs"] = plain(extra["kargs"])
    args = extra.get("args")
    if args is not None:
        doc["training_args"] = plain(vars(args) if hasattr(args, "__dict__") else args)
    return doc


def convert(src: str, dst: str, expect: ModelConfig = None, size=None,
            trust_pickle=False) -> int:
    cfg, state, layout, extra = config_and_state(read_checkpoint(src, trust_pickle), size,
                                                 expect)
    model = FreDSNet(cfg)
    check_names(model, state)
    model.load_state_dict(state, strict=True)
    return export.export(model.eval(), dst, provenance(src, layout, extra))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("src", metavar="IN.pth")
    ap.add_argument("dst", metavar="OUT.safetensors")
    ap.add_argument("--input-size", type=parse_size, default=None, metavar="HxW",
                    help="input size recorded in the file (default 256x512 for the "
                         "authors' checkpoint and state_dicts, the stored one for panonav "
                         "checkpoints)")
    ap.add_argument("--config", default=None, choices=configs.NAMES,
                    help="refuse the checkpoint unless it has this named configuration's "
                         "widths (default: any widths, read from the tensors)")
    ap.add_argument("--trust-pickle", action="store_true",
                    help="allow arbitrary objects in the checkpoint (runs pickle code)")
    args = ap.parse_args(argv)
    torch.set_num_threads(2)
    try:
        expect = configs.get(args.config) if args.config else None
        n = convert(args.src, args.dst, expect, args.input_size, args.trust_pickle)
    except (ConversionError, ValueError, OSError) as e:
        print("convert_checkpoint: %s" % e, file=sys.stderr)
        return EXIT_BAD_INPUT
    print("wrote %s: %d tensors" % (args.dst, n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
