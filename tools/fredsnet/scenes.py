# SPDX-License-Identifier: Apache-2.0
"""A panonav-scenegen folder as in-memory arrays for training (docs/SCENEGEN.md)."""

import glob
import os
from typing import Tuple

import numpy as np
from PIL import Image

DEPTH_UNITS_PER_METRE = 512.0
DEPTH_INVALID = 65535
CACHE_NAME = ".panonav_train_cache.npz"


def scene_ids(folder: str):
    """Scene prefixes (NNNNNN) that have all three images, sorted."""
    ids = []
    for rgb in sorted(glob.glob(os.path.join(folder, "[0-9]" * 6 + "_rgb.png"))):
        prefix = rgb[:-len("_rgb.png")]
        if os.path.exists(prefix + "_depth.png") and os.path.exists(prefix + "_labels.png"):
            ids.append(os.path.basename(prefix))
    return ids


def read_scene(folder: str, scene: str) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rgb uint8 HxWx3, depth uint16 HxW in scenegen units, labels uint8 HxW)."""
    base = os.path.join(folder, scene)
    rgb = np.asarray(Image.open(base + "_rgb.png").convert("RGB"))
    depth_img = Image.open(base + "_depth.png")
    depth = np.asarray(depth_img, dtype=np.uint16) if depth_img.mode.startswith("I") else None
    if depth is None:
        raise ValueError("%s_depth.png: expected a 16-bit grey PNG, got mode %s"
                         % (base, depth_img.mode))
    labels = np.asarray(Image.open(base + "_labels.png"))
    if labels.ndim != 2 or depth.shape != rgb.shape[:2] or labels.shape != rgb.shape[:2]:
        raise ValueError("%s: rgb %s, depth %s and labels %s do not match"
                         % (base, rgb.shape, depth.shape, labels.shape))
    return rgb, depth, labels


def depth_metres(depth_units: np.ndarray) -> np.ndarray:
    """Scenegen depth units to metres, invalid pixels as NaN."""
    m = depth_units.astype(np.float32) / DEPTH_UNITS_PER_METRE
    m[depth_units == DEPTH_INVALID] = np.nan
    return m


class SceneSet:
    """All scenes of a folder, decoded once (and cached beside them, keyed by the scene list)."""

    def __init__(self, folder: str, limit: int = 0, use_cache: bool = True):
        ids = scene_ids(folder)
        if limit:
            ids = ids[:limit]
        if not ids:
            raise ValueError("%s: no scenegen scenes (NNNNNN_rgb.png, _depth.png, _labels.png)"
                             % folder)
        self.folder, self.ids = folder, ids
        cache = os.path.join(folder, CACHE_NAME)
        if use_cache and os.path.exists(cache):
            with np.load(cache) as z:
                if list(z["ids"]) == ids:
                    self.rgb, self.depth, self.labels = z["rgb"], z["depth"], z["labels"]
                    return
        scenes = [read_scene(folder, s) for s in ids]
        self.rgb = np.stack([s[0] for s in scenes])
        self.depth = np.stack([s[1] for s in scenes])
        self.labels = np.stack([s[2] for s in scenes])
        if use_cache:
            tmp = cache + ".tmp.npz"
            np.savez(tmp, ids=np.array(ids), rgb=self.rgb, depth=self.depth, labels=self.labels)
            os.replace(tmp, cache)

    def __len__(self):
        return len(self.ids)

    @property
    def size(self) -> Tuple[int, int]:
        return self.rgb.shape[1], self.rgb.shape[2]

    def class_frequencies(self, num_classes: int) -> np.ndarray:
        counts = np.bincount(self.labels.reshape(-1), minlength=num_classes)[:num_classes]
        return counts.astype(np.float64) / max(1, counts.sum())
