#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes tests/fixtures/qat/: what tools/tests/test_qat.py holds the QAT simulation to.

    make_qat_fixture.py RANGES.json SCENE_RGB.png [--panonav build/bin/panonav]

- convs.json: the `convs` list of a `panonav calibrate` document of the lite architecture
  (which fp32 tensors make each int8 conv; it depends on the architecture, not the weights);
- rgb.png: one 256x128 training-set panorama (made with /work/train/lo/000100_rgb.png, a
  frame on which requantising the convolutions in float32 (QatNet(exact=False)) already
  differs from the engine: 0.46 % in depth, 99.77 % of labels; the exact simulation gives the
  engine's labels and depth there, as on the other 7 training frames 101-107 measured);
- engine_depth.npy, engine_labels.npy: the int8 engine's depth and labels for it with the
  pinned int8 test pair (tests/fixtures/int8/demo-lite-int8.safetensors).
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

TOOLS = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(TOOLS)
OUT = os.path.join(REPO, "tests", "fixtures", "qat")
INT8 = os.path.join(REPO, "tests", "fixtures", "int8", "demo-lite-int8.safetensors")


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    p.add_argument("ranges")
    p.add_argument("rgb")
    p.add_argument("--panonav", default=os.path.join(REPO, "build", "bin", "panonav"))
    args = p.parse_args(argv)
    os.makedirs(OUT, exist_ok=True)
    with open(args.ranges) as f:
        convs = json.load(f)["convs"]
    with open(os.path.join(OUT, "convs.json"), "w") as f:
        f.write("[\n" + ",\n".join(json.dumps(c, sort_keys=True) for c in convs) + "\n]\n")
    shutil.copyfile(args.rgb, os.path.join(OUT, "rgb.png"))
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([args.panonav, "infer", INT8, os.path.join(OUT, "rgb.png"), "--out", d,
                        "--threads", "1"], check=True)
        depth = np.load(os.path.join(d, "depth.npy")).astype(np.float32).squeeze()
        logits = np.load(os.path.join(d, "logits.npy"))
    # logits are stored H x W x C or C x H x W; the class axis is the short one.
    axis = int(np.argmin(logits.shape))
    np.save(os.path.join(OUT, "engine_depth.npy"), depth)
    np.save(os.path.join(OUT, "engine_labels.npy"), logits.argmax(axis).astype(np.uint8))
    print("make_qat_fixture: wrote %s (%d convs)" % (OUT, len(convs)))


if __name__ == "__main__":
    main(sys.argv[1:])
