# SPDX-License-Identifier: Apache-2.0
"""The layouts a FreDSNet checkpoint comes in, and the widths its tensors imply.

Accepted (tools/README.md, "Checkpoint formats"):
  * the authors' release, as their training code saves it: {'args': ..., 'kargs':
    {'num_classes', 'backbone'}, 'state_dict': ...};
  * a bare state_dict (what `torch.save(model.state_dict())` writes);
  * either of those saved from nn.DataParallel / DistributedDataParallel, whose every name
    starts with 'module.';
  * panonav training checkpoints: {'panonav_config': <config dict>, 'model': state_dict}.
The widths are read from the tensors' shapes, not assumed, and checked against `kargs`.
"""

from typing import Dict, Optional, Tuple

import torch

from .model_config import ModelConfig

_FX = "feature_extractor.encoder."
_DATA_PARALLEL = "module."


class LayoutError(Exception):
    pass


def _is_state_dict(obj) -> bool:
    return (isinstance(obj, dict) and len(obj) > 0
            and all(isinstance(k, str) for k in obj)
            and all(isinstance(v, torch.Tensor) for v in obj.values()))


def _strip_data_parallel(state: Dict[str, torch.Tensor]) -> Dict[str, torch.Tensor]:
    prefixed = [k for k in state if k.startswith(_DATA_PARALLEL)]
    if not prefixed:
        return state
    if len(prefixed) != len(state):
        plain = sorted(k for k in state if not k.startswith(_DATA_PARALLEL))
        raise LayoutError("state_dict mixes 'module.'-prefixed names (nn.DataParallel) with "
                          "plain ones, e.g. %r" % plain[0])
    return {k[len(_DATA_PARALLEL):]: v for k, v in state.items()}


def unwrap(ckpt) -> Tuple[str, Dict[str, torch.Tensor], dict]:
    """(layout name, state_dict without any 'module.' prefix, the checkpoint's other fields)."""
    if _is_state_dict(ckpt):
        return "state_dict", _strip_data_parallel(dict(ckpt)), {}
    if not isinstance(ckpt, dict):
        raise LayoutError("checkpoint is a %s, expected a dict" % type(ckpt).__name__)
    if "panonav_config" in ckpt:
        if not _is_state_dict(ckpt.get("model")):
            raise LayoutError("panonav checkpoint holds no state_dict under 'model'")
        return "panonav", _strip_data_parallel(dict(ckpt["model"])), {
            "panonav_config": ckpt["panonav_config"]}
    if "state_dict" in ckpt:
        state = ckpt["state_dict"]
        if not _is_state_dict(state):
            raise LayoutError("'state_dict' is not a dict of tensors")
        extra = {k: v for k, v in ckpt.items() if k != "state_dict"}
        if "kargs" in extra and not isinstance(extra["kargs"], dict):
            raise LayoutError("'kargs' is a %s, expected a dict" % type(extra["kargs"]).__name__)
        return "authors", _strip_data_parallel(dict(state)), extra
    raise LayoutError("unrecognised checkpoint: keys %s; expected a state_dict, the authors' "
                      "{'args', 'kargs', 'state_dict'}, or panonav's {'panonav_config', "
                      "'model'}" % sorted(map(str, ckpt))[:8])


def _dim(state, name: str, axis: int) -> int:
    if name not in state:
        raise LayoutError("cannot read the widths: tensor %r is missing" % name)
    shape = tuple(state[name].shape)
    if len(shape) <= axis:
        raise LayoutError("cannot read the widths: tensor %r has shape %s" % (name, list(shape)))
    return int(shape[axis])


def infer_backbone(state) -> str:
    if _FX + "layer1.0.conv3.weight" in state:
        return "resnet50"
    blocks = {int(k[len(_FX + "layer3."):].split(".")[0]) for k in state
              if k.startswith(_FX + "layer3.")}
    if blocks == set(range(2)):
        return "resnet18"
    if blocks == set(range(6)):
        return "resnet34"
    raise LayoutError("cannot tell the backbone: %s has blocks %s (ResNet-18 has 2, "
                      "ResNet-34 and -50 have 6)" % (_FX + "layer3", sorted(blocks)))


def infer_config(state, input_hw: Tuple[int, int]) -> ModelConfig:
    """The configuration whose tensor shapes these are."""
    backbone = infer_backbone(state)
    out = "SemanticSegmentator.outSemanticConv.Conv.weight"
    return ModelConfig(
        backbone=backbone,
        stem_width=_dim(state, _FX + "conv1.weight", 0),
        stage_planes=[_dim(state, _FX + "layer%d.0.conv1.weight" % s, 0) for s in range(1, 5)],
        latent=_dim(state, "Encoder.convB4.layer1.4.Conv.weight", 0),
        decoder_tail=[_dim(state, "Decoder.U%d.0.layer1.4.Conv.weight" % u, 0) for u in (1, 2)],
        head_width=_dim(state, out, 1), num_classes=_dim(state, out, 0),
        input_h=input_hw[0], input_w=input_hw[1])


def check_kargs(kargs: Optional[dict], cfg: ModelConfig) -> None:
    """The authors' kargs must say what the tensors say."""
    if not kargs:
        return
    if "num_classes" in kargs and int(kargs["num_classes"]) != cfg.num_classes:
        raise LayoutError("kargs num_classes is %r but the class conv has %d outputs"
                          % (kargs["num_classes"], cfg.num_classes))
    if "backbone" in kargs and str(kargs["backbone"]) != cfg.backbone:
        raise LayoutError("kargs backbone is %r but the tensors are a %s"
                          % (kargs["backbone"], cfg.backbone))
