# SPDX-License-Identifier: Apache-2.0
"""Reference model -> panonav model file (docs/MODEL_FORMAT.md)."""

import json
from typing import List, Optional, Tuple

import numpy as np
import torch

from . import safetensors_io
from .model import FreDSNet
from .model_config import ModelConfig

METADATA_KEY = "panonav"
PROVENANCE_KEY = "panonav.provenance"  # docs/MODEL_FORMAT.md, "Provenance"


def used_tensors(model: FreDSNet) -> List[Tuple[str, Tuple[int, ...]]]:
    """(name, shape) of every tensor the forward pass reads, as stored in the file."""
    sd = model.state_dict()
    return [(name, tuple(sd[name].shape)) for name in model.used_names()]


def export_arrays(model: FreDSNet):
    sd = model.state_dict()
    arrays = {}
    for name in model.used_names():
        t = sd[name].detach().to(torch.float32).cpu().contiguous()
        arrays[name] = t.numpy()
    return arrays


def export(model: FreDSNet, path: str, provenance: Optional[dict] = None) -> int:
    """Writes the model file; returns the number of tensors written."""
    arrays = export_arrays(model)
    meta = {METADATA_KEY: model.cfg.to_json()}
    if provenance:
        meta[PROVENANCE_KEY] = json.dumps(provenance, sort_keys=True)
    safetensors_io.save(path, arrays, meta)
    return len(arrays)


def read_config(path: str) -> ModelConfig:
    _, meta = safetensors_io.load(path)
    return ModelConfig.from_json(meta[METADATA_KEY])


def load_model(path: str) -> FreDSNet:
    """Rebuilds the reference model from a panonav file (unused tensors keep defaults)."""
    arrays, meta = safetensors_io.load(path)
    model = FreDSNet(ModelConfig.from_json(meta[METADATA_KEY]))
    expected = set(model.used_names())
    missing, extra = sorted(expected - set(arrays)), sorted(set(arrays) - expected)
    if missing or extra:
        raise ValueError("%s: missing %s, unexpected %s" % (path, missing, extra))
    sd = {k: torch.from_numpy(np.array(v)) for k, v in arrays.items()}
    # Shared PReLUs are stored once; both of their names point at the same tensor.
    model.load_state_dict(sd, strict=False)
    return model.eval()
