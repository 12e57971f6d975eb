# SPDX-License-Identifier: Apache-2.0
"""What every dataset loader shares: the sample convention, image reading, resizing.

A sample is a dict with
- "rgb": uint8 H x W x 3, equirectangular, row 0 up, centre column forward;
- "depth": float32 H x W, metres along each pixel's ray, NaN where there is no valid depth;
- "labels": uint8 H x W, class indices in docs/FREDSNET.md order (0 unknown, 1 beam ... 13
  window), 0 where the dataset has no label (it is ignored by the loss and the metrics),
all at the training size. Loaders read a dataset in its published layout and map its own
classes to these 13 through one table per dataset (docs/TRAINING.md lists them).

Resizing: RGB by area averaging when shrinking (PIL's box filter; bilinear when enlarging);
depth and labels by nearest neighbour at the pixel centres, so that no depth is invented
between a chair and the wall behind it and an invalid pixel stays invalid.
"""

import os
from typing import Dict, List, Sequence, Tuple

import numpy as np
from PIL import Image

from ..model_config import SPEC_CLASS_NAMES

CLASS_NAMES = list(SPEC_CLASS_NAMES)
NUM_CLASSES = len(CLASS_NAMES)
CLASS_INDEX = {name: i for i, name in enumerate(CLASS_NAMES)}

_RESAMPLE = getattr(Image, "Resampling", Image)


class DataError(ValueError):
    """A dataset file is missing, unreadable or not what its dataset's layout says."""


def class_table(mapping: Dict[str, str], size: int, names: Sequence[str]) -> np.ndarray:
    """uint8 lookup table index -> FreDSNet class from {dataset class name: FreDSNet name}."""
    lut = np.zeros(size, dtype=np.uint8)
    for i, name in enumerate(names):
        if name is not None:
            lut[i] = CLASS_INDEX[mapping[name]]
    return lut


def open_image(path: str) -> Image.Image:
    if not os.path.isfile(path):
        raise DataError("%s: missing file" % path)
    try:
        im = Image.open(path)
        im.load()
    except Exception as e:  # PIL raises many types for a damaged file
        raise DataError("%s: cannot read the image: %s" % (path, e))
    return im


def read_rgb(path: str) -> np.ndarray:
    im = open_image(path)
    if im.mode not in ("RGB", "RGBA", "L", "P"):
        raise DataError("%s: expected an 8-bit colour image, got mode %s" % (path, im.mode))
    return np.asarray(im.convert("RGB"))


def read_gray16(path: str) -> np.ndarray:
    """A 16-bit grey PNG as uint16."""
    im = open_image(path)
    if im.mode not in ("I;16", "I;16B", "I;16L", "I"):
        raise DataError("%s: expected a 16-bit grey PNG, got mode %s" % (path, im.mode))
    a = np.asarray(im)
    if a.dtype != np.uint16:
        if a.size and (a.min() < 0 or a.max() > 65535):
            raise DataError("%s: values outside 16 bits" % path)
        a = a.astype(np.uint16)
    return a


def read_index8(path: str) -> np.ndarray:
    """An 8-bit index image (grey or palette; the palette is not applied) as uint8."""
    im = open_image(path)
    if im.mode not in ("L", "P"):
        raise DataError("%s: expected an 8-bit index PNG (grey or palette) holding class "
                        "numbers, got mode %s" % (path, im.mode))
    return np.asarray(im).astype(np.uint8)


def read_rgb_exact(path: str) -> np.ndarray:
    """An 8-bit RGB image whose colours are data (no palette or alpha conversion guesses)."""
    im = open_image(path)
    if im.mode == "RGBA":
        im = im.convert("RGB")
    if im.mode != "RGB":
        raise DataError("%s: expected an 8-bit RGB image, got mode %s" % (path, im.mode))
    return np.asarray(im)


def centre_indices(n_src: int, n_dst: int) -> np.ndarray:
    """Source index whose pixel contains each destination pixel's centre:
    floor((i + 0.5) * n_src / n_dst), in integers."""
    i = np.arange(n_dst, dtype=np.int64)
    return ((2 * i + 1) * n_src) // (2 * n_dst)


def resize_nearest(a: np.ndarray, size: Tuple[int, int]) -> np.ndarray:
    h, w = size
    if a.shape[:2] == (h, w):
        return a
    return a[centre_indices(a.shape[0], h)][:, centre_indices(a.shape[1], w)]


def resize_rgb(rgb: np.ndarray, size: Tuple[int, int]) -> np.ndarray:
    h, w = size
    if rgb.shape[:2] == (h, w):
        return rgb
    shrink = rgb.shape[0] >= h and rgb.shape[1] >= w
    im = Image.fromarray(rgb).resize((w, h), _RESAMPLE.BOX if shrink else _RESAMPLE.BILINEAR)
    return np.asarray(im)


def make_sample(rgb: np.ndarray, depth: np.ndarray, labels: np.ndarray,
                size: Tuple[int, int], where: str) -> Dict[str, np.ndarray]:
    """Checks that the three images agree and resizes them; depth must already be metres
    (float, NaN invalid) or is given at full size with the same shape as rgb."""
    if depth.shape != rgb.shape[:2] or labels.shape != rgb.shape[:2]:
        raise DataError("%s: rgb %s, depth %s and labels %s differ in size"
                        % (where, rgb.shape[:2], depth.shape, labels.shape))
    return {"rgb": np.ascontiguousarray(resize_rgb(rgb, size)),
            "depth": np.ascontiguousarray(resize_nearest(depth, size), dtype=np.float32),
            "labels": np.ascontiguousarray(resize_nearest(labels, size), dtype=np.uint8)}


def units_to_metres(units: np.ndarray, per_metre: float, invalid: Sequence[int]) -> np.ndarray:
    m = units.astype(np.float32) / np.float32(per_metre)
    for v in invalid:
        m[units == v] = np.nan
    return m


DEPTH_UNITS_PER_METRE = 512.0  # the scenegen and Stanford2D3D encoding
DEPTH_INVALID = 65535


def metres_to_units(depth: np.ndarray) -> np.ndarray:
    """Metres -> uint16 steps of 1/512 m, 65535 for NaN, <= 0 and what does not fit."""
    with np.errstate(invalid="ignore"):
        u = np.round(depth.astype(np.float64) * DEPTH_UNITS_PER_METRE)
        bad = ~np.isfinite(u) | (u <= 0) | (u >= DEPTH_INVALID)
    return np.where(bad, DEPTH_INVALID, u).astype(np.uint16)


def quantise_depth(depth: np.ndarray) -> np.ndarray:
    return units_to_metres(metres_to_units(depth), DEPTH_UNITS_PER_METRE, (DEPTH_INVALID,))


def evenly_spaced(n: int, k: int) -> List[int]:
    """k indices spread over range(n) (all of them when k >= n or k <= 0)."""
    if k <= 0 or k >= n:
        return list(range(n))
    return sorted({(i * n) // k for i in range(k)})


class Source:
    """A dataset in its published layout, as samples at one size (see the module docstring).

    Subclasses set `kind`, `has_labels` and `items` (one entry per sample, a tuple of the
    sample's file paths) and implement `decode(i)`; `load(i)` then rounds the depth to the
    1/512 m steps of the scenegen/Stanford2D3D encoding (65535 steps: up to 127.998 m), so
    that a sample is the same whether it was decoded now or read back from the cache
    (cache.py stores that encoding). The rounding is at most 1 mm.
    """

    kind = "?"
    has_labels = True

    def __init__(self, root: str, size: Tuple[int, int]):
        self.root = root
        self.size = tuple(size)
        self.items: List = []

    def __len__(self) -> int:
        return len(self.items)

    def item_name(self, i: int) -> str:
        return str(self.items[i])

    def decode(self, i: int) -> Dict[str, np.ndarray]:
        raise NotImplementedError

    def load(self, i: int) -> Dict[str, np.ndarray]:
        s = self.decode(i)
        s["depth"] = quantise_depth(s["depth"])
        return s

    def fingerprint(self) -> List:
        """What identifies the decoded samples (for the cache key): file names and sizes."""
        out = []
        for it in self.items:
            paths = it if isinstance(it, tuple) else (it,)
            for p in paths:
                p = str(p)
                out.append([os.path.relpath(p, self.root), os.path.getsize(p)
                            if os.path.exists(p) else -1])
        return out

    def class_counts(self, num_classes: int, limit: int) -> np.ndarray:
        """Pixel counts per class over up to `limit` evenly spaced samples."""
        counts = np.zeros(num_classes, dtype=np.int64)
        for i in evenly_spaced(len(self), limit):
            lab = self.load(i)["labels"]
            counts += np.bincount(lab.reshape(-1), minlength=num_classes)[:num_classes]
        return counts
