# SPDX-License-Identifier: Apache-2.0
"""The machinery of a training run that is not the training itself: the device and mixed
precision it runs with, the random state a resume restores exactly, and the checkpoint file
(tools/train.py; docs/TRAINING.md)."""

import json
import os
import random

import numpy as np
import torch


class TrainError(Exception):
    """A usage or environment problem: reported on one line, exit status 2."""


def pick_device(args, world):
    want = args.device
    if want == "auto":
        want = "cuda" if torch.cuda.is_available() else "cpu"
    if want == "cpu":
        return torch.device("cpu")
    if not torch.cuda.is_available():
        raise TrainError("--device cuda: torch %s sees no CUDA device (built with CUDA %s)"
                         % (torch.__version__, torch.version.cuda or "none"))
    count = torch.cuda.device_count()
    if world.local_rank >= count:
        raise TrainError("process %d on this machine (LOCAL_RANK) but only %d CUDA devices: "
                         "start at most %d processes per machine"
                         % (world.local_rank, count, count))
    torch.cuda.set_device(world.local_rank)
    return torch.device("cuda", world.local_rank)


def pick_amp(args, device):
    """(autocast dtype or None, whether a GradScaler is needed)."""
    if not args.amp:
        return None, False
    kind = args.amp_dtype or "auto"
    if device.type == "cuda":
        if kind == "bf16":
            if not torch.cuda.is_bf16_supported():
                raise TrainError("--amp-dtype bf16: this GPU has no bfloat16 support")
            return torch.bfloat16, False
        return torch.float16, True
    if kind == "fp16":
        raise TrainError("--amp-dtype fp16 needs CUDA: torch %s autocasts to float16 on GPUs "
                         "only (use bf16 on CPU, or no --amp)" % torch.__version__)
    return torch.bfloat16, False


def step_seed(seed, step, rank):
    """The global torch seed of a step (dropout draws from it); other processes get their
    own masks."""
    base = seed * 1000003 + step
    if rank == 0:
        return base
    return int(np.random.SeedSequence([base, rank]).generate_state(1, np.uint64)[0]) >> 1


def rng_state(device):
    np_state = np.random.get_state()
    state = {"torch": torch.get_rng_state(), "python": random.getstate(),
             "numpy": {"name": np_state[0], "keys": torch.from_numpy(np_state[1].astype(np.int64)),
                       "pos": int(np_state[2]), "has_gauss": int(np_state[3]),
                       "cached_gaussian": float(np_state[4])}}
    if device.type == "cuda":
        state["cuda"] = torch.cuda.get_rng_state(device)
    return state


def set_rng_state(state, device):
    if not state:
        return
    torch.set_rng_state(state["torch"])
    random.setstate(state["python"])
    n = state["numpy"]
    np.random.set_state((n["name"], n["keys"].numpy().astype(np.uint32), n["pos"],
                         n["has_gauss"], n["cached_gaussian"]))
    if device.type == "cuda" and "cuda" in state:
        torch.cuda.set_rng_state(state["cuda"], device)


def to_cpu(obj):
    """CPU copies of the tensors in nested dicts and lists: a checkpoint written on a GPU
    then loads anywhere."""
    if torch.is_tensor(obj):
        return obj.detach().cpu()
    if isinstance(obj, dict):
        return type(obj)((k, to_cpu(v)) for k, v in obj.items())
    if isinstance(obj, (list, tuple)):
        return type(obj)(to_cpu(v) for v in obj)
    return obj


def save_checkpoint(path, model, opt, scaler, step, args, best, class_freq, device):
    tmp = path + ".tmp"
    # "panonav_config" + "model" is what tools/convert_checkpoint.py reads.
    torch.save({"model": to_cpu(model.state_dict()), "opt": to_cpu(opt.state_dict()),
                "scaler": scaler.state_dict(), "step": step,
                "config": model.cfg.to_json(), "panonav_config": json.loads(model.cfg.to_json()),
                "args": vars(args), "best": best, "class_freq": [float(f) for f in class_freq],
                "rng": rng_state(device)}, tmp)
    os.replace(tmp, path)
