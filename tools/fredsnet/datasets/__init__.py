# SPDX-License-Identifier: Apache-2.0
"""Training data: scenegen folders and real panorama datasets in their published layouts.

    spec = parse_spec("stanford2d3d:/data/2d3ds/area_[12346]:2")   # KIND:PATH[:WEIGHT]
    src = open_source(spec, size=(256, 512))
    sample = src.load(0)    # {"rgb", "depth", "labels"}, see common.py

KINDS lists the loaders; docs/TRAINING.md describes each layout and its class table.
"""

import glob
import os
from typing import List, NamedTuple, Optional, Tuple

from .common import CLASS_NAMES, NUM_CLASSES, DataError, Source
from .exr import ExrError

__all__ = ["CLASS_NAMES", "NUM_CLASSES", "DataError", "DataSpec", "ExrError", "KINDS", "Source",
           "expand", "open_source", "parse_spec"]

KINDS = ("scenegen", "stanford2d3d", "matterport3d60", "structured3d")


class DataSpec(NamedTuple):
    kind: str
    path: str
    weight: float

    def label(self) -> str:
        return "%s:%s" % (self.kind, self.path)


def parse_spec(text: str) -> DataSpec:
    """KIND:PATH[:WEIGHT] or a plain PATH (scenegen, weight 1). PATH may be a glob pattern."""
    kind, rest = "scenegen", text
    head, sep, tail = text.partition(":")
    if sep and head in KINDS:
        kind, rest = head, tail
    elif sep and head and "/" not in head and "." not in head and os.path.sep not in head:
        raise DataError("%s: unknown data kind %r (known: %s)" % (text, head, ", ".join(KINDS)))
    weight = 1.0
    path, sep, tail = rest.rpartition(":")
    if sep:
        try:
            weight = float(tail)
        except ValueError:
            path = rest  # a colon inside the path
    else:
        path = rest
    if not path:
        raise DataError("%s: no path in the data source" % text)
    if not weight > 0 or weight != weight or weight == float("inf"):
        raise DataError("%s: the weight must be a positive number, got %r" % (text, tail))
    return DataSpec(kind, path, weight)


def expand(path: str) -> List[str]:
    if glob.has_magic(path):
        found = sorted(p for p in glob.glob(path) if os.path.isdir(p))
        if not found:
            raise DataError("%s: the pattern matches no folder" % path)
        return found
    return [path]  # each loader says what it misses there


def open_source(spec: DataSpec, size: Optional[Tuple[int, int]], limit: int = 0,
                cache: Optional[str] = None) -> Source:
    """The source of a spec at `size` (H, W). size None: scenegen at its own size (others
    need a size). limit: scenegen reads only its first `limit` scenes per folder."""
    folders = expand(spec.path)
    if spec.kind == "scenegen":
        from .scenegen import ScenegenSource
        return ScenegenSource(folders, size, limit=limit)
    if size is None:
        raise ValueError("open_source: %s needs a size" % spec.kind)
    if spec.kind == "stanford2d3d":
        from .stanford2d3d import Stanford2D3DSource as cls
    elif spec.kind == "matterport3d60":
        from .matterport3d60 import Matterport3D60Source as cls
    elif spec.kind == "structured3d":
        from .structured3d import Structured3DSource as cls
    else:
        raise DataError("unknown data kind %r" % spec.kind)
    src = cls(folders, size)
    if cache:
        from .cache import CachedSource
        src = CachedSource(src, cache)
    return src
