# SPDX-License-Identifier: Apache-2.0
"""The training batches: which sample goes where, as a pure function of (seed, step, slot).

Global sample j of step s (0 <= j < the global batch) draws, from a random generator seeded
with (seed, s, j) alone, first its source (by the sources' weights), then a sample of that
source (uniformly), then its augmentation. Nothing carries over from one step to the next,
so
- a resumed run takes exactly the samples an uninterrupted one would;
- any number of loader workers gives the same batches;
- process r of W (DistributedDataParallel) loads slots [r B/W, (r+1) B/W) of each step's
  global batch B, and the union over the processes is the one-process batch.
"""

from typing import Dict, List, Sequence

import numpy as np
import torch

from ..augment import apply_params, draw_params
from .common import Source


def sample_rng(seed: int, step: int, slot: int) -> np.random.Generator:
    return np.random.default_rng([seed, step, slot])


class Mixture:
    """Sources drawn by weight."""

    def __init__(self, sources: Sequence[Source], weights: Sequence[float]):
        if len(sources) != len(weights) or not sources:
            raise ValueError("Mixture: one weight per source, at least one source")
        for s in sources:
            if len(s) == 0:
                raise ValueError("Mixture: source %s has no samples" % s.root)
        self.sources = list(sources)
        w = np.asarray(weights, dtype=np.float64)
        self.probabilities = w / w.sum()
        self.cumulative = np.cumsum(self.probabilities)

    def draw(self, rng: np.random.Generator):
        """(source index, sample index)."""
        s = int(np.searchsorted(self.cumulative, rng.random(), side="right"))
        s = min(s, len(self.sources) - 1)  # the sum may round to just under 1
        return s, int(rng.integers(len(self.sources[s])))


def to_tensors(sample: Dict[str, np.ndarray]):
    rgb = torch.from_numpy(np.ascontiguousarray(sample["rgb"])).permute(2, 0, 1).float() / 255.0
    depth = torch.from_numpy(np.ascontiguousarray(sample["depth"], dtype=np.float32)).unsqueeze(0)
    labels = torch.from_numpy(sample["labels"].astype(np.int64))
    return rgb, depth, labels


class TrainSet(torch.utils.data.Dataset):
    """Indexed by (step, slot); yields one augmented sample as tensors."""

    def __init__(self, mixture: Mixture, seed: int, colour: float, width: int):
        self.mixture, self.seed, self.colour, self.width = mixture, seed, colour, width

    def __len__(self):  # not used by the step sampler; DataLoader wants it for some checks
        return 1 << 62

    def plan(self, step: int, slot: int):
        """(source, sample index, augmentation) of a slot, without loading anything."""
        rng = sample_rng(self.seed, step, slot)
        s, i = self.mixture.draw(rng)
        p = draw_params(lambda n: int(rng.integers(n)), rng.random, self.width, self.colour)
        return s, i, p

    def __getitem__(self, key):
        step, slot = key
        s, i, p = self.plan(step, slot)
        rgb, depth, labels = to_tensors(self.mixture.sources[s].load(i))
        rgb, depth, labels = apply_params(rgb, depth, labels, p)
        return {"rgb": rgb, "depth": depth, "labels": labels, "source": s}


class StepBatches(torch.utils.data.Sampler):
    """For each step in [start, end): this process's slots of the global batch."""

    def __init__(self, start: int, end: int, global_batch: int, rank: int = 0, world: int = 1):
        if global_batch % world:
            raise ValueError("the global batch %d does not split evenly over %d processes"
                             % (global_batch, world))
        self.start, self.end = start, end
        per = global_batch // world
        self.slots = list(range(rank * per, (rank + 1) * per))

    def __iter__(self):
        for step in range(self.start, self.end):
            yield [(step, j) for j in self.slots]

    def __len__(self):
        return max(0, self.end - self.start)


def collate(items: List[dict]) -> dict:
    return {"rgb": torch.stack([it["rgb"] for it in items]),
            "depth": torch.stack([it["depth"] for it in items]),
            "labels": torch.stack([it["labels"] for it in items]),
            "source": torch.tensor([it["source"] for it in items], dtype=torch.int64)}


def worker_init(_worker_id: int):
    # One thread per loader worker: the workers are the parallelism.
    torch.set_num_threads(1)
