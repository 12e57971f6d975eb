# SPDX-License-Identifier: Apache-2.0
"""Several training processes through torch.distributed, as `torchrun` starts them.

torchrun sets RANK, WORLD_SIZE, LOCAL_RANK and LOCAL_WORLD_SIZE (and MASTER_ADDR/PORT) in
each process; without them train.py runs as one process and none of this is used. The
backend is NCCL between GPUs and gloo between CPU processes.
"""

import os
from typing import NamedTuple

import torch
import torch.distributed as td


class World(NamedTuple):
    rank: int = 0
    size: int = 1
    local_rank: int = 0
    local_size: int = 1

    @property
    def enabled(self) -> bool:
        return self.size > 1

    @property
    def main(self) -> bool:
        return self.rank == 0


def from_env() -> World:
    """The process's place in the run, from torchrun's variables (one process without them)."""
    if "WORLD_SIZE" not in os.environ:
        return World()
    try:
        size = int(os.environ["WORLD_SIZE"])
        rank = int(os.environ.get("RANK", "0"))
        local_rank = int(os.environ.get("LOCAL_RANK", str(rank)))
        local_size = int(os.environ.get("LOCAL_WORLD_SIZE", str(size)))
    except ValueError as e:
        raise SystemExit("train.py: bad torchrun environment (RANK/WORLD_SIZE/LOCAL_RANK): %s" % e)
    if not 0 <= rank < size or not 0 <= local_rank < local_size:
        raise SystemExit("train.py: RANK %d / WORLD_SIZE %d / LOCAL_RANK %d do not fit together"
                         % (rank, size, local_rank))
    return World(rank, size, local_rank, local_size)


def init(world: World, device: torch.device) -> str:
    """Joins the process group; returns the backend name ('' for one process)."""
    if not world.enabled:
        return ""
    backend = "nccl" if device.type == "cuda" else "gloo"
    if not td.is_available():
        raise SystemExit("train.py: this torch has no torch.distributed")
    td.init_process_group(backend=backend, init_method="env://")
    return backend


def shutdown() -> None:
    if td.is_available() and td.is_initialized():
        td.destroy_process_group()


def all_sum(t: torch.Tensor) -> torch.Tensor:
    """Sum over all processes (in place; returns t)."""
    if td.is_available() and td.is_initialized():
        td.all_reduce(t, op=td.ReduceOp.SUM)
    return t


def any_true(flag: bool, device: torch.device) -> bool:
    """True on every process when it is True on any: the processes stop at the same step."""
    if not (td.is_available() and td.is_initialized()):
        return flag
    t = torch.tensor([1.0 if flag else 0.0], device=device)
    td.all_reduce(t, op=td.ReduceOp.MAX)
    return bool(t.item() > 0)


def broadcast(obj, src: int = 0):
    """`obj` of process `src` on every process (picklable objects)."""
    if not (td.is_available() and td.is_initialized()):
        return obj
    box = [obj]
    td.broadcast_object_list(box, src=src)
    return box[0]


def barrier() -> None:
    if td.is_available() and td.is_initialized():
        td.barrier()
