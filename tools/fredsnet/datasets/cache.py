# SPDX-License-Identifier: Apache-2.0
"""An on-disk cache of decoded, resized samples (train.py --cache DIR).

Decoding a 4096 x 2048 Stanford2D3D panorama (its three PNGs) takes about 0.6 s of CPU time;
a GPU trains on hundreds of samples a second. The cache keeps every sample at the training
size in memory-mapped .npy arrays, filled the first time each sample is drawn, so that later
epochs (and the other processes of a run on the same machine, through the page cache) read it
back instead: RGB as uint8, labels as uint8, depth as uint16 in the 1/512 m encoding that
every real-dataset sample is rounded to anyway (common.Source.load), so a sample is the same
with and without the cache.

One folder per source and training size, named by a hash of the source's kind, size, file
names and file sizes: a changed dataset gets a new folder. A sample's "done" flag is set
after its data; a sample half-written by a killed process is simply decoded again. After a
machine crash, delete the folder (the flags may reach the disk before the data).
"""

import fcntl
import hashlib
import json
import os

import numpy as np

from .common import (DEPTH_INVALID, DEPTH_UNITS_PER_METRE, Source,
                     metres_to_units, units_to_metres)

VERSION = 1


class CachedSource(Source):
    def __init__(self, src: Source, cache_dir: str):
        super().__init__(src.root, src.size)
        self.src, self.kind, self.has_labels, self.items = src, src.kind, src.has_labels, src.items
        h, w = self.size
        key = hashlib.sha1(json.dumps({"version": VERSION, "kind": src.kind, "size": [h, w],
                                       "files": src.fingerprint()}).encode()).hexdigest()
        self.dir = os.path.join(cache_dir, "%s-%dx%d-%s" % (src.kind, w, h, key[:16]))
        self.shapes = {"rgb": ((len(src), h, w, 3), np.uint8),
                       "depth": ((len(src), h, w), np.uint16),
                       "labels": ((len(src), h, w), np.uint8),
                       "done": ((len(src),), np.uint8)}
        self._create()
        self._maps, self._pid = None, None

    def _create(self):
        os.makedirs(self.dir, exist_ok=True)
        meta = os.path.join(self.dir, "meta.json")
        with open(os.path.join(self.dir, ".lock"), "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # one creator among processes and ranks
            if os.path.exists(meta):
                return
            for name, (shape, dtype) in self.shapes.items():
                np.lib.format.open_memmap(os.path.join(self.dir, name + ".npy"), mode="w+",
                                          dtype=dtype, shape=shape).flush()
            with open(meta + ".tmp", "w") as f:
                json.dump({"kind": self.kind, "root": self.src.root, "size": list(self.size),
                           "samples": len(self.src)}, f)
            os.replace(meta + ".tmp", meta)

    def maps(self):
        # Opened per process: loader workers are forked after the source is built.
        if self._pid != os.getpid():
            self._maps = {name: np.load(os.path.join(self.dir, name + ".npy"), mmap_mode="r+")
                          for name in self.shapes}
            self._pid = os.getpid()
        return self._maps

    def item_name(self, i):
        return self.src.item_name(i)

    def fingerprint(self):
        return self.src.fingerprint()

    def load(self, i: int):
        m = self.maps()
        if not m["done"][i]:
            s = self.src.load(i)
            m["rgb"][i] = s["rgb"]
            m["depth"][i] = metres_to_units(s["depth"])
            m["labels"][i] = s["labels"]
            m["done"][i] = 1
        return {"rgb": np.array(m["rgb"][i]),
                "depth": units_to_metres(m["depth"][i], DEPTH_UNITS_PER_METRE, (DEPTH_INVALID,)),
                "labels": np.array(m["labels"][i])}
