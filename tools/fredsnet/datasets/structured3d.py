# SPDX-License-Identifier: Apache-2.0
"""Structured3D panoramas in their published layout (the "full" furniture configuration).

    ROOT/scene_<5 digits>/2D_rendering/<room id>/panorama/full/rgb_rawlight.png
    ROOT/scene_.../2D_rendering/<room id>/panorama/full/depth.png     16-bit millimetres, 0 = none
    ROOT/scene_.../2D_rendering/<room id>/panorama/full/semantic.png  8-bit NYU40 class ids

PATH may be the folder holding the scene_* folders, its parent (PATH/Structured3D/scene_*)
or one scene folder. The dataset documents semantic.png as 8-bit integers with the NYUv2
40-label ids (1 wall ... 40 otherprop, 0 unlabelled); the files are palette PNGs whose
palette only colours them for display, so the pixel values are read, not the colours. The
NYU40 -> FreDSNet table is NYU40_TO_CLASS below (docs/TRAINING.md says why each is where it
is). Depth: metres = value / 1000; 0 means no reading. The panoramas' depth is taken to be the
distance along the ray from the camera centre, as for Stanford2D3D and scenegen (assumed from
the renderer; the dataset's documentation does not say).
"""

import glob
import os
from typing import List, Tuple

import numpy as np

from .common import (CLASS_INDEX, DataError, Source, read_gray16, read_index8, read_rgb,
                     resize_nearest, resize_rgb, units_to_metres)

UNITS_PER_METRE = 1000.0
RGB_NAME = "rgb_rawlight.png"

# NYU40 id: (NYU40 name, FreDSNet class). Rules, so that the table can be checked:
# - the classes both sets have map by name (bookshelf = bookcase, desk = table);
# - flat things hung flush on a wall map to board (picture, mirror, whiteboard): like
#   Stanford2D3D's boards and scenegen's wall patches they change the look of a wall, not
#   its depth;
# - window coverings (blinds, curtain) map to window, over which they hang;
# - a floor mat is walkable floor; a counter is a work surface like a table;
# - everything else that stands in the room (beds, cabinets, appliances, bathroom fittings,
#   small objects, other*) is clutter, as in Stanford2D3D, which has no finer classes.
NYU40_TO_CLASS = {
    1: ("wall", "wall"), 2: ("floor", "floor"), 3: ("cabinet", "clutter"),
    4: ("bed", "clutter"), 5: ("chair", "chair"), 6: ("sofa", "sofa"), 7: ("table", "table"),
    8: ("door", "door"), 9: ("window", "window"), 10: ("bookshelf", "bookcase"),
    11: ("picture", "board"), 12: ("counter", "table"), 13: ("blinds", "window"),
    14: ("desk", "table"), 15: ("shelves", "bookcase"), 16: ("curtain", "window"),
    17: ("dresser", "clutter"), 18: ("pillow", "clutter"), 19: ("mirror", "board"),
    20: ("floor mat", "floor"), 21: ("clothes", "clutter"), 22: ("ceiling", "ceiling"),
    23: ("books", "clutter"), 24: ("refrigerator", "clutter"), 25: ("television", "clutter"),
    26: ("paper", "clutter"), 27: ("towel", "clutter"), 28: ("shower curtain", "clutter"),
    29: ("box", "clutter"), 30: ("whiteboard", "board"), 31: ("person", "clutter"),
    32: ("nightstand", "clutter"), 33: ("toilet", "clutter"), 34: ("sink", "clutter"),
    35: ("lamp", "clutter"), 36: ("bathtub", "clutter"), 37: ("bag", "clutter"),
    38: ("otherstructure", "clutter"), 39: ("otherfurniture", "clutter"),
    40: ("otherprop", "clutter"),
}


def label_table() -> np.ndarray:
    """uint8[256]: NYU40 id -> FreDSNet class; 0 and ids past 40 are unknown (0)."""
    lut = np.zeros(256, dtype=np.uint8)
    for k, (_, cls) in NYU40_TO_CLASS.items():
        lut[k] = CLASS_INDEX[cls]
    return lut


def scene_folders(path: str) -> List[str]:
    if not os.path.isdir(path):
        raise DataError("%s: no such folder" % path)
    if os.path.isdir(os.path.join(path, "2D_rendering")):
        return [path]
    for base in (path, os.path.join(path, "Structured3D")):
        found = sorted(d for d in glob.glob(os.path.join(base, "scene_*")) if os.path.isdir(d))
        if found:
            return found
    raise DataError("%s: not a Structured3D folder (no scene_* folders in it or in "
                    "Structured3D/ under it, and no 2D_rendering/ here)" % path)


class Structured3DSource(Source):
    kind = "structured3d"
    has_labels = True

    def __init__(self, folders: List[str], size: Tuple[int, int]):
        super().__init__(folders[0], size)
        self.lut = label_table()
        scenes = [s for f in folders for s in scene_folders(f)]
        self.root = os.path.commonpath([os.path.abspath(s) for s in scenes])
        for scene in scenes:
            pattern = os.path.join(scene, "2D_rendering", "*", "panorama", "full", RGB_NAME)
            for rgb in sorted(glob.glob(pattern)):
                d = os.path.dirname(rgb)
                depth, sem = os.path.join(d, "depth.png"), os.path.join(d, "semantic.png")
                for p in (depth, sem):
                    if not os.path.isfile(p):
                        raise DataError("%s: missing, %s has no %s" % (p, d, os.path.basename(p)))
                self.items.append((rgb, depth, sem))
        if not self.items:
            raise DataError("%s: no Structured3D panoramas (scene_*/2D_rendering/*/panorama/"
                            "full/%s)" % (", ".join(folders), RGB_NAME))

    def item_name(self, i: int) -> str:
        return self.items[i][0]

    def decode(self, i: int):
        rgb_path, depth_path, sem_path = self.items[i]
        rgb = read_rgb(rgb_path)
        units = read_gray16(depth_path)
        sem = read_index8(sem_path)
        if units.shape != rgb.shape[:2] or sem.shape != rgb.shape[:2]:
            raise DataError("%s: rgb %s, depth %s and semantic %s differ in size"
                            % (rgb_path, rgb.shape[:2], units.shape, sem.shape))
        units = resize_nearest(units, self.size)
        labels = self.lut[resize_nearest(sem, self.size)]
        return {"rgb": np.ascontiguousarray(resize_rgb(rgb, self.size)),
                "depth": units_to_metres(units, UNITS_PER_METRE, (0,)),
                "labels": np.ascontiguousarray(labels)}
