# SPDX-License-Identifier: Apache-2.0
"""Named configurations: the published model and small test variants."""

from .model_config import ModelConfig

_NAMED = {
    "published": dict(backbone="resnet50", stem_width=64, stage_planes=[64, 128, 256, 512],
                      latent=1024, decoder_tail=[64, 16], head_width=128, num_classes=14,
                      input_h=256, input_w=512),
    # FreDSNet-Lite, the shipped demo's configuration (models/README.md says why this one):
    # ResNet-18 at a quarter of its widths, 1.10 M parameters, 1.42 GMAC at 512 x 256.
    "lite": dict(backbone="resnet18", stem_width=16, stage_planes=[16, 32, 64, 128],
                 latent=128, decoder_tail=[32, 16], head_width=16, num_classes=14,
                 input_h=256, input_w=512),
    "tiny18": dict(backbone="resnet18", stem_width=8, stage_planes=[8, 16, 32, 64],
                   latent=32, decoder_tail=[16, 8], head_width=16, num_classes=14,
                   input_h=64, input_w=128),
    # 96 rows: FFT heights 24, 12, 6, 3 are not powers of two.
    "tiny34": dict(backbone="resnet34", stem_width=8, stage_planes=[4, 8, 16, 32],
                   latent=16, decoder_tail=[8, 8], head_width=8, num_classes=14,
                   input_h=96, input_w=192),
    "tiny50": dict(backbone="resnet50", stem_width=8, stage_planes=[4, 8, 8, 16],
                   latent=32, decoder_tail=[16, 8], head_width=16, num_classes=5,
                   input_h=32, input_w=64),
}

NAMES = tuple(_NAMED)


def get(name: str) -> ModelConfig:
    if name not in _NAMED:
        raise KeyError("unknown config %r (known: %s)" % (name, ", ".join(NAMES)))
    return ModelConfig(**_NAMED[name])
