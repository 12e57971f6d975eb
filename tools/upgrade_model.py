#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Upgrades a panonav model file to the current format version (docs/MODEL_FORMAT.md).

    upgrade_model.py IN.safetensors OUT.safetensors

Version 1 -> 2: the head mediators' tensors (and, in int8 files, their activation entries)
gain the Sequential index of the authors' code, ScaleMediator.<i>.layer1.* ->
ScaleMediator.<i>.0.layer1.*. Tensor data and every other metadata entry are copied
unchanged. OUT may not be IN; it is written next to its final name and renamed into place.
"""

import argparse
import json
import os
import re
import sys

from fredsnet import safetensors_io

EXIT_BAD_INPUT = 2
_V1_MEDIATOR = re.compile(r"^(SemanticSegmentator|DepthEstimator)\.ScaleMediator\.(\d+)\.layer1\.")


def rename(name: str) -> str:
    return _V1_MEDIATOR.sub(r"\1.ScaleMediator.\2.0.layer1.", name)


def upgrade_config(doc: dict) -> dict:
    version = doc.get("version")
    if version == 2:
        raise ValueError("already format version 2")
    if version != 1:
        raise ValueError("format version %r; this tool upgrades version 1" % (version,))
    doc = dict(doc, version=2)
    q = doc.get("quantisation")
    if isinstance(q, dict) and isinstance(q.get("activations"), dict):
        doc["quantisation"] = dict(q, activations={rename(k): v
                                                   for k, v in q["activations"].items()})
    return doc


def upgrade(src: str, dst: str) -> int:
    """Writes dst; returns the number of tensors renamed."""
    if os.path.exists(dst) and os.path.samefile(src, dst):
        raise ValueError("output is the input file")
    arrays, meta = safetensors_io.load(src)
    if "panonav" not in meta:
        raise ValueError("%s: no 'panonav' metadata (not a panonav model file)" % src)
    meta = dict(meta, panonav=json.dumps(upgrade_config(json.loads(meta["panonav"]))))
    out = {rename(k): v for k, v in arrays.items()}
    tmp = dst + ".tmp"
    safetensors_io.save(tmp, out, meta)
    os.replace(tmp, dst)
    return sum(1 for k in arrays if rename(k) != k)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("src", metavar="IN.safetensors")
    ap.add_argument("dst", metavar="OUT.safetensors")
    args = ap.parse_args(argv)
    try:
        n = upgrade(args.src, args.dst)
    except (ValueError, OSError) as e:
        print("upgrade_model: %s" % e, file=sys.stderr)
        return EXIT_BAD_INPUT
    print("wrote %s: format version 2, %d mediator tensors renamed" % (args.dst, n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
