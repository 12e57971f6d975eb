#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Shows or sets where a panonav model file's weights came from (docs/MODEL_FORMAT.md,
"Provenance").

    provenance.py MODEL                       print the provenance entry
    provenance.py MODEL --set FILE.json       replace it with FILE.json's object
    provenance.py MODEL --merge FILE.json     add or replace the keys of FILE.json's object

Tensors and the configuration are copied unchanged; the file is rewritten next to itself and
renamed into place, so a failure leaves the original intact.
"""

import argparse
import hashlib
import json
import os
import sys

from fredsnet import safetensors_io
from fredsnet.export import PROVENANCE_KEY

EXIT_BAD_INPUT = 2


def sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read(path: str) -> dict:
    _, meta = safetensors_io.load(path)
    return json.loads(meta[PROVENANCE_KEY]) if PROVENANCE_KEY in meta else {}


def write(path: str, doc: dict) -> None:
    if not isinstance(doc, dict):
        raise ValueError("provenance must be a JSON object, got %s" % type(doc).__name__)
    arrays, meta = safetensors_io.load(path)
    if "panonav" not in meta:
        raise ValueError("%s: no 'panonav' metadata (not a panonav model file)" % path)
    meta = dict(meta)
    meta[PROVENANCE_KEY] = json.dumps(doc, sort_keys=True)
    tmp = path + ".tmp"
    safetensors_io.save(tmp, arrays, meta)
    os.replace(tmp, path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--set", metavar="FILE.json")
    group.add_argument("--merge", metavar="FILE.json")
    args = ap.parse_args(argv)
    try:
        if not (args.set or args.merge):
            print(json.dumps(read(args.model), indent=2, sort_keys=True))
            return 0
        with open(args.set or args.merge) as f:
            doc = json.load(f)
        if args.merge:
            doc = dict(read(args.model), **doc)
        write(args.model, doc)
    except (ValueError, OSError, KeyError) as e:
        print("provenance: %s" % e, file=sys.stderr)
        return EXIT_BAD_INPUT
    print("%s: provenance has %d entries" % (args.model, len(doc)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
