# SPDX-License-Identifier: Apache-2.0
"""Matterport3D panoramas as distributed in 3D60 (Zenodo, "Central viewpoint" part).

    ROOT/Matterport3D/<n>_<scan><k>_color_0_Left_Down_0.0.png   8-bit RGB, 512 x 256
    ROOT/Matterport3D/<n>_<scan><k>_depth_0_Left_Down_0.0.exr   float depth in metres

PATH may be the 3D60 root (its Matterport3D folder is used) or the Matterport3D folder. Only
the central ("Left_Down") viewpoint is read; 3D60's Right and Up renderings are the same room
from a shifted camera, meant for stereo.

3D60 has no semantic labels: every label is 0 (unknown), which the loss and the metrics
ignore, so this source trains depth only (and the semantic head sees its images through the
shared encoder). Depth is read from the EXR by fredsnet/datasets/exr.py (Debian has no
Python OpenEXR binding). Which value 3D60 writes where the Matterport mesh has a hole is not
documented, so every value that cannot be a depth is invalid (NaN): not finite, not > 0, or
beyond MAX_DEPTH_M.
"""

import glob
import os
from typing import List, Tuple

import numpy as np

from . import exr
from .common import DataError, Source, make_sample, read_rgb

COLOR_SUFFIX = "_color_0_Left_Down_0.0.png"
DEPTH_SUFFIX = "_depth_0_Left_Down_0.0.exr"
# Beyond what any indoor panorama sees and what the 16-bit scenegen encoding holds.
MAX_DEPTH_M = 127.99


def scene_folder(path: str) -> str:
    if not os.path.isdir(path):
        raise DataError("%s: no such folder" % path)
    sub = os.path.join(path, "Matterport3D")
    return sub if os.path.isdir(sub) else path


class Matterport3D60Source(Source):
    kind = "matterport3d60"
    has_labels = False

    def __init__(self, folders: List[str], size: Tuple[int, int]):
        super().__init__(folders[0], size)
        dirs = [scene_folder(f) for f in folders]
        self.root = os.path.commonpath([os.path.abspath(d) for d in dirs])
        for d in dirs:
            for rgb in sorted(glob.glob(os.path.join(d, "*" + COLOR_SUFFIX))):
                depth = rgb[:-len(COLOR_SUFFIX)] + DEPTH_SUFFIX
                if not os.path.isfile(depth):
                    raise DataError("%s: missing depth map for %s" % (depth, rgb))
                self.items.append((rgb, depth))
        if not self.items:
            raise DataError("%s: no 3D60 Matterport3D panoramas (*%s)"
                            % (", ".join(dirs), COLOR_SUFFIX))

    def item_name(self, i: int) -> str:
        return self.items[i][0]

    def decode(self, i: int):
        rgb_path, depth_path = self.items[i]
        rgb = read_rgb(rgb_path)
        try:
            depth = exr.read_depth(depth_path)
        except OSError as e:
            raise DataError("%s: %s" % (depth_path, e))
        with np.errstate(invalid="ignore"):
            bad = ~np.isfinite(depth) | (depth <= 0) | (depth > MAX_DEPTH_M)
        depth = np.where(bad, np.float32(np.nan), depth).astype(np.float32)
        labels = np.zeros(rgb.shape[:2], dtype=np.uint8)
        return make_sample(rgb, depth, labels, self.size, rgb_path)
