#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Converts a FreDSNet PyTorch checkpoint into a panonav model file.

    convert_checkpoint.py IN.pth OUT.safetensors [--input-size HxW] [--config NAME]

Two input formats are recognised:
  * the authors' release: {'args': ..., 'kargs': {'num_classes', 'backbone'},
    'state_dict': ...}; the widths are those of --config (default: published);
  * panonav training checkpoints: {'panonav_config': <config dict of
    docs/MODEL_FORMAT.md>, 'model': state_dict}.
Names are checked strictly: any missing, unexpected or mis-shaped tensor is listed and
the conversion fails with exit status 2.
"""

import argparse
import pickle
import sys

import torch

from fredsnet import checkpoint_reader, configs, export
from fredsnet.model import FreDSNet
from fredsnet.model_config import ModelConfig

EXIT_BAD_INPUT = 2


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


def config_and_state(ckpt, base: ModelConfig, size):
    """(ModelConfig, state_dict) for either checkpoint format."""
    if not isinstance(ckpt, dict):
        raise ConversionError("checkpoint is a %s, expected a dict" % type(ckpt).__name__)
    if "panonav_config" in ckpt:
        cfg = ModelConfig.from_dict(dict(ckpt["panonav_config"]))
        state = ckpt.get("model")
        if size is not None:
            cfg = cfg.replace(input_h=size[0], input_w=size[1])
    elif "state_dict" in ckpt and "kargs" in ckpt:
        kargs = ckpt["kargs"]
        backbone = kargs.get("backbone", base.backbone)
        if backbone != base.backbone:
            raise ConversionError("kargs backbone %r, but the --config widths are for %r"
                                  % (backbone, base.backbone))
        h, w = size if size is not None else (256, 512)
        cfg = base.replace(num_classes=int(kargs.get("num_classes", base.num_classes)),
                           input_h=h, input_w=w)
        state = ckpt["state_dict"]
    else:
        raise ConversionError("unrecognised checkpoint: keys %s; expected 'state_dict' and "
                              "'kargs' (authors) or 'panonav_config' and 'model' (panonav)"
                              % sorted(ckpt)[:8])
    if not isinstance(state, dict):
        raise ConversionError("checkpoint holds no state_dict")
    return cfg, state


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


def convert(src: str, dst: str, base: ModelConfig, size=None, trust_pickle=False) -> int:
    cfg, state = config_and_state(read_checkpoint(src, trust_pickle), base, size)
    model = FreDSNet(cfg)
    check_names(model, state)
    model.load_state_dict(state, strict=True)
    return export.export(model.eval(), dst)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("src", metavar="IN.pth")
    ap.add_argument("dst", metavar="OUT.safetensors")
    ap.add_argument("--input-size", type=parse_size, default=None, metavar="HxW",
                    help="input size recorded in the file (default 256x512 for the "
                         "authors' checkpoint, the stored one for panonav checkpoints)")
    ap.add_argument("--config", default="published", choices=configs.NAMES,
                    help="widths for an authors' checkpoint (default: published)")
    ap.add_argument("--trust-pickle", action="store_true",
                    help="allow arbitrary objects in the checkpoint (runs pickle code)")
    args = ap.parse_args(argv)
    torch.set_num_threads(2)
    try:
        n = convert(args.src, args.dst, configs.get(args.config), args.input_size,
                    args.trust_pickle)
    except (ConversionError, ValueError) as e:
        print("convert_checkpoint: %s" % e, file=sys.stderr)
        return EXIT_BAD_INPUT
    print("wrote %s: %d tensors" % (args.dst, n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
