# SPDX-License-Identifier: Apache-2.0
"""Stanford 2D-3D-Semantics (2D-3D-S) equirectangular panoramas in their published layout.

    ROOT/area_1/pano/rgb/camera_<uuid>_<room>_frame_equirectangular_domain_rgb.png
    ROOT/area_1/pano/depth/camera_..._domain_depth.png        16-bit, 1/512 m, 65535 = none
    ROOT/area_1/pano/semantic/camera_..._domain_semantic.png  RGB colour = label index
    ROOT/assets/semantic_labels.json                           ["<UNK>_0_<UNK>_0", ...]
    (area_2 ... area_4, area_5a, area_5b, area_6 alike)

PATH may be the root (every area_* under it) or one area folder (then the labels file is
looked for in PATH/assets, PATH, PATH/../assets and PATH/..). Per the dataset's README, the
semantic image's colour is a 24-bit index, R * 65536 + G * 256 + B, into the label list, and
pixels without data are #0D0D0D, an index past the end of the list; any such index is
unknown here. Each entry is named "<class>_<instance>_<room type>_<room number>", and its
class (the text before the first "_") is one of the dataset's 13 classes or "<UNK>". The 13
are the classes FreDSNet was published with, so the table is the identity by name.

Depth is the dataset's own encoding, the one panonav-scenegen copies: metres = value / 512,
65535 where data is missing (0 is treated as invalid too). The README defines the
panoramas' depth as the distance from the camera's centre point (not z-depth), as
scenegen's is.
"""

import glob
import json
import os
from typing import List, Tuple

import numpy as np

from .common import (CLASS_INDEX, DataError, Source, read_gray16, read_rgb, read_rgb_exact,
                     resize_nearest, resize_rgb, units_to_metres)

# The dataset's class name -> FreDSNet class (docs/TRAINING.md, "Stanford2D3D").
CLASS_MAP = {
    "<UNK>": "<UNK>", "beam": "beam", "board": "board", "bookcase": "bookcase",
    "ceiling": "ceiling", "chair": "chair", "clutter": "clutter", "column": "column",
    "door": "door", "floor": "floor", "sofa": "sofa", "table": "table", "wall": "wall",
    "window": "window",
}
UNITS_PER_METRE = 512.0
INVALID = 65535
RGB_SUFFIX = "_rgb.png"


def find_labels_file(path: str) -> str:
    candidates = [os.path.join(path, "assets", "semantic_labels.json"),
                  os.path.join(path, "semantic_labels.json"),
                  os.path.join(os.path.dirname(os.path.abspath(path)), "assets",
                               "semantic_labels.json"),
                  os.path.join(os.path.dirname(os.path.abspath(path)), "semantic_labels.json")]
    for c in candidates:
        if os.path.isfile(c):
            return c
    raise DataError("%s: no semantic_labels.json (looked in %s); it is assets/"
                    "semantic_labels.json of the 2D-3D-Semantics repository"
                    % (path, ", ".join(candidates)))


def label_table(labels_file: str) -> np.ndarray:
    """uint8 table: label index -> FreDSNet class, one entry past the end for 'unknown'."""
    try:
        with open(labels_file, encoding="utf-8") as f:
            names = json.load(f)
    except (OSError, ValueError) as e:
        raise DataError("%s: cannot read the label list: %s" % (labels_file, e))
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise DataError("%s: expected a JSON list of label names" % labels_file)
    lut = np.zeros(len(names) + 1, dtype=np.uint8)
    for i, full in enumerate(names):
        cls = full.split("_")[0]
        if cls not in CLASS_MAP:
            raise DataError("%s: entry %d (%r) has class %r, which is not one of the dataset's "
                            "13 classes or <UNK>" % (labels_file, i, full, cls))
        lut[i] = CLASS_INDEX[CLASS_MAP[cls]]
    return lut


def area_folders(path: str) -> List[str]:
    if not os.path.isdir(path):
        raise DataError("%s: no such folder" % path)
    if os.path.isdir(os.path.join(path, "pano", "rgb")):
        return [path]
    areas = sorted(d for d in glob.glob(os.path.join(path, "area_*"))
                   if os.path.isdir(os.path.join(d, "pano", "rgb")))
    if not areas:
        raise DataError("%s: not a Stanford2D3D folder (no pano/rgb here and no area_*/pano/rgb "
                        "under it)" % path)
    return areas


class Stanford2D3DSource(Source):
    kind = "stanford2d3d"
    has_labels = True

    def __init__(self, folders: List[str], size: Tuple[int, int]):
        super().__init__(folders[0], size)
        areas = [a for f in folders for a in area_folders(f)]
        self.lut = label_table(find_labels_file(folders[0]))
        self.root = os.path.commonpath([os.path.abspath(a) for a in areas])
        for area in areas:
            pano = os.path.join(area, "pano")
            for rgb in sorted(glob.glob(os.path.join(pano, "rgb", "*" + RGB_SUFFIX))):
                stem = os.path.basename(rgb)[:-len(RGB_SUFFIX)]
                depth = os.path.join(pano, "depth", stem + "_depth.png")
                sem = os.path.join(pano, "semantic", stem + "_semantic.png")
                for p in (depth, sem):
                    if not os.path.isfile(p):
                        raise DataError("%s: missing %s for %s" % (p, os.path.basename(p), rgb))
                self.items.append((rgb, depth, sem))
        if not self.items:
            raise DataError("%s: no panoramas (pano/rgb/*_rgb.png)" % ", ".join(folders))

    def item_name(self, i: int) -> str:
        return self.items[i][0]

    def decode_semantic(self, sem: np.ndarray) -> np.ndarray:
        idx = ((sem[..., 0].astype(np.int64) << 16) | (sem[..., 1].astype(np.int64) << 8)
               | sem[..., 2].astype(np.int64))
        return self.lut[np.minimum(idx, len(self.lut) - 1)]

    def decode(self, i: int):
        rgb_path, depth_path, sem_path = self.items[i]
        rgb = read_rgb(rgb_path)
        units = read_gray16(depth_path)
        sem = read_rgb_exact(sem_path)
        if units.shape != rgb.shape[:2] or sem.shape[:2] != rgb.shape[:2]:
            raise DataError("%s: rgb %s, depth %s and semantic %s differ in size"
                            % (rgb_path, rgb.shape[:2], units.shape, sem.shape[:2]))
        # Nearest-neighbour picks whole pixels, so decoding after resizing gives the same
        # labels for far less work at 4096 x 2048.
        units = resize_nearest(units, self.size)
        labels = self.decode_semantic(resize_nearest(sem, self.size))
        depth = units_to_metres(units, UNITS_PER_METRE, (INVALID, 0))
        return {"rgb": np.ascontiguousarray(resize_rgb(rgb, self.size)),
                "depth": np.ascontiguousarray(depth), "labels": np.ascontiguousarray(labels)}
