# SPDX-License-Identifier: Apache-2.0
"""panonav-scenegen folders (docs/SCENEGEN.md) as a training source.

The scenes are small and decoded once into memory (fredsnet/scenes.py, with its cache file
beside them); at another training size each sample is resized as the other loaders do.
"""

from typing import List, Tuple

import numpy as np

from .. import scenes
from .common import DataError, Source, make_sample, units_to_metres


class ScenegenSource(Source):
    kind = "scenegen"
    has_labels = True

    def __init__(self, folders: List[str], size: Tuple[int, int] = None, limit: int = 0):
        super().__init__(folders[0], size or (0, 0))
        self.sets = []
        for folder in folders:
            try:
                self.sets.append(scenes.SceneSet(folder, limit=limit))
            except ValueError as e:
                raise DataError(str(e))
            except OSError as e:
                raise DataError("%s: %s" % (folder, e))
        self.native = self.sets[0].size
        for s in self.sets[1:]:
            if s.size != self.native:
                raise DataError("%s: scenes are %dx%d, %s's are %dx%d" % (
                    s.folder, s.size[1], s.size[0], self.sets[0].folder, self.native[1],
                    self.native[0]))
        if size is None:
            self.size = self.native
        self.items = [(k, i) for k, s in enumerate(self.sets) for i in range(len(s))]

    def item_name(self, i: int) -> str:
        k, j = self.items[i]
        return "%s/%s" % (self.sets[k].folder, self.sets[k].ids[j])

    def load(self, i: int):
        k, j = self.items[i]
        s = self.sets[k]
        depth = units_to_metres(s.depth[j], scenes.DEPTH_UNITS_PER_METRE, (scenes.DEPTH_INVALID,))
        if self.size == self.native:
            return {"rgb": s.rgb[j], "depth": depth, "labels": s.labels[j]}
        return make_sample(s.rgb[j], depth, s.labels[j], self.size, self.item_name(i))

    def fingerprint(self):
        return [[s.folder, s.ids] for s in self.sets]

    def class_counts(self, num_classes: int, limit: int = 0) -> np.ndarray:
        # Every scene, at its own size: what train.py has always weighted the classes by.
        counts = np.zeros(num_classes, dtype=np.int64)
        for s in self.sets:
            counts += np.bincount(s.labels.reshape(-1), minlength=num_classes)[:num_classes]
        return counts
