#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Checkpoints laid out as the authors' code saves them convert and run in the engine.

    checkpoint_layouts_test.py PANONAV_BINARY

For two architectures (ResNet-18 with 14 classes, ResNet-50 with 5), a randomly initialised
reference network with the authors' module structure (head mediators are
Sequential(WConv, Upsample), so their tensors are ScaleMediator.<i>.0.layer1.*) is saved in
each accepted layout: the authors' {'args', 'kargs', 'state_dict'}, a bare state_dict, and
both of those from nn.DataParallel ('module.' names). Each converts with
tools/convert_checkpoint.py with no width option, and `panonav infer` on the converted file
must match the PyTorch reference to 1e-4 of the output range. A checkpoint with the
pre-version-2 mediator names must be refused, naming them. Run by CTest (label python).
"""

import os
import re
import subprocess
import sys
import tempfile

import numpy as np
import torch
from PIL import Image

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOLS = os.path.join(REPO, "tools")
sys.path.insert(0, TOOLS)

from fredsnet import configs, random_init  # noqa: E402
from fredsnet.model import FreDSNet  # noqa: E402
from fredsnet.test_image import smooth_rgb  # noqa: E402

TOLERANCE = 1e-4  # of the output's range
FAILURES = []
PASSED = []


def check(ok: bool, what: str) -> None:
    print("%s: %s" % ("ok" if ok else "FAIL", what))
    (PASSED if ok else FAILURES).append(what)


def reference(config: str, seed: int, png: str):
    """A random network of `config` and an 8-bit input written to png, as torch sees it."""
    torch.manual_seed(seed)
    cfg = configs.get(config)
    model = FreDSNet(cfg).eval()
    random_init.randomise(model, seed)
    rgb8 = np.round(smooth_rgb(cfg.input_h, cfg.input_w, seed) * 255).astype(np.uint8)
    Image.fromarray(rgb8).save(png)
    x = torch.from_numpy(rgb8.astype(np.float32) / 255).permute(2, 0, 1)[None].contiguous()
    random_init.calibrate(model, x)
    with torch.no_grad():
        depth, logits = model(x)
    return model, depth[0, 0].numpy(), logits[0].numpy()


def layouts(model: FreDSNet, backbone: str):
    """name -> the object torch.save writes, as each training set-up would save it."""
    plain = model.state_dict()
    parallel = torch.nn.DataParallel(model).state_dict()
    assert all(k.startswith("module.") for k in parallel)
    kargs = {"num_classes": model.cfg.num_classes, "backbone": backbone}
    args = {"lr": 1e-4, "batch_size": 4, "epochs": 300, "dataset": "stanford2d3d"}
    return {
        "authors": {"args": args, "kargs": kargs, "state_dict": plain},
        "state_dict": plain,
        "authors, DataParallel": {"args": args, "kargs": kargs, "state_dict": parallel},
        "state_dict, DataParallel": parallel,
    }


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, cwd=TOOLS)


def convert(src: str, dst: str):
    return run([sys.executable, os.path.join(TOOLS, "convert_checkpoint.py"), src, dst,
                "--input-size", "%dx%d" % tuple(np.load(src + ".hw.npy"))])


def engine_outputs(panonav: str, model_file: str, png: str, out: str):
    r = run([panonav, "infer", model_file, png, "--out", out, "--threads", "1"])
    if r.returncode != 0:
        return None, None, r.stderr
    return np.load(os.path.join(out, "depth.npy")), np.load(os.path.join(out, "logits.npy")), ""


def relative_error(got: np.ndarray, want: np.ndarray) -> float:
    span = float(want.max() - want.min())
    return float(np.abs(got.astype(np.float64) - want).max()) / max(span, 1e-12)


def case(panonav: str, tmp: str, config: str, backbone: str, seed: int) -> None:
    png = os.path.join(tmp, config + ".png")
    model, depth, logits = reference(config, seed, png)
    for i, (name, ckpt) in enumerate(layouts(model, backbone).items()):
        src = os.path.join(tmp, "%s_%d.pth" % (config, i))
        torch.save(ckpt, src)
        np.save(src + ".hw.npy", np.array([model.cfg.input_h, model.cfg.input_w]))
        dst = os.path.join(tmp, "%s_%d.safetensors" % (config, i))
        r = convert(src, dst)
        label = "%s, %s layout" % (config, name)
        check(r.returncode == 0, "%s converts (%s)" % (label, r.stderr.strip()[-300:]))
        if r.returncode != 0:
            continue
        d, lg, err = engine_outputs(panonav, dst, png, os.path.join(tmp, "out%d" % i))
        check(d is not None, "%s runs in the engine %s" % (label, err.strip()))
        if d is None:
            continue
        ed, el = relative_error(d, depth), relative_error(lg, logits)
        check(ed <= TOLERANCE, "%s: depth within %g of range (%.2e)" % (label, TOLERANCE, ed))
        check(el <= TOLERANCE, "%s: logits within %g of range (%.2e)" % (label, TOLERANCE, el))


def old_prefix_refused(tmp: str) -> None:
    model = FreDSNet(configs.get("tiny18"))
    old = re.compile(r"^(SemanticSegmentator|DepthEstimator)\.ScaleMediator\.(\d+)\.0\.layer1\.")
    sd = {old.sub(r"\1.ScaleMediator.\2.layer1.", k): v for k, v in model.state_dict().items()}
    src = os.path.join(tmp, "old.pth")
    torch.save({"args": {}, "kargs": {"num_classes": 14, "backbone": "resnet18"},
                "state_dict": sd}, src)
    np.save(src + ".hw.npy", np.array([64, 128]))
    r = convert(src, os.path.join(tmp, "old.safetensors"))
    check(r.returncode == 2, "old mediator prefix: exit status 2 (got %d)" % r.returncode)
    check("unexpected: SemanticSegmentator.ScaleMediator.0.layer1.0.Conv.weight" in r.stderr,
          "old mediator prefix: the old name is listed as unexpected")
    check("missing:    DepthEstimator.ScaleMediator.2.0.layer1.4.Conv.weight" in r.stderr,
          "old mediator prefix: the authors' name is listed as missing")
    check(not os.path.exists(os.path.join(tmp, "old.safetensors")),
          "old mediator prefix: no output file")


def main(argv) -> int:
    if len(argv) != 2:
        print(__doc__)
        return 2
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as tmp:
        case(argv[1], tmp, "tiny18", "resnet18", 5)
        case(argv[1], tmp, "tiny50", "resnet50", 6)
        old_prefix_refused(tmp)
    print("checks: %d passed, %d failed" % (len(PASSED), len(FAILURES)))
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
