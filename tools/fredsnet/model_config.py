# SPDX-License-Identifier: Apache-2.0
"""The architecture configuration stored in a panonav model file (docs/MODEL_FORMAT.md)."""

import dataclasses
import json
from typing import List

FORMAT = "panonav.fredsnet"
# 2: head mediators under the authors' exact names, ScaleMediator.<i>.0.layer1.* (1 lacked
# the Sequential's ".0"; tools/upgrade_model.py converts).
VERSION = 2
BACKBONES = ("resnet18", "resnet34", "resnet50")

# docs/FREDSNET.md, index order of the published 14-class model.
SPEC_CLASS_NAMES = ["<UNK>", "beam", "board", "bookcase", "ceiling", "chair", "clutter",
                    "column", "door", "floor", "sofa", "table", "wall", "window"]

IMAGENET_MEAN = [0.485, 0.456, 0.406]
IMAGENET_STD = [0.229, 0.224, 0.225]


def default_class_names(num_classes: int) -> List[str]:
    if num_classes == len(SPEC_CLASS_NAMES):
        return list(SPEC_CLASS_NAMES)
    return ["class%d" % i for i in range(num_classes)]


@dataclasses.dataclass
class ModelConfig:
    backbone: str = "resnet50"
    stem_width: int = 64
    stage_planes: List[int] = dataclasses.field(default_factory=lambda: [64, 128, 256, 512])
    latent: int = 1024
    decoder_tail: List[int] = dataclasses.field(default_factory=lambda: [64, 16])
    head_width: int = 128
    num_classes: int = 14
    input_h: int = 256
    input_w: int = 512
    mean: List[float] = dataclasses.field(default_factory=lambda: list(IMAGENET_MEAN))
    std: List[float] = dataclasses.field(default_factory=lambda: list(IMAGENET_STD))
    class_names: List[str] = dataclasses.field(default_factory=list)
    format: str = FORMAT
    version: int = VERSION
    precision: str = "fp32"

    def __post_init__(self):
        if not self.class_names:
            self.class_names = default_class_names(self.num_classes)
        self.validate()

    @property
    def expansion(self) -> int:
        return 4 if self.backbone == "resnet50" else 1

    @property
    def feature_widths(self) -> List[int]:
        """f1..f4: backbone output widths at 1/4, 1/8, 1/16, 1/32."""
        return [p * self.expansion for p in self.stage_planes]

    @property
    def decoder_widths(self) -> List[int]:
        """d1..d6."""
        f = self.feature_widths
        return [f[3], f[2], f[1], f[0]] + list(self.decoder_tail)

    def validate(self):
        def fail(key, why):
            raise ValueError("config key '%s': %s" % (key, why))

        if self.format != FORMAT:
            fail("format", "expected %r, got %r" % (FORMAT, self.format))
        if self.version == 1:
            fail("version", "version 1 file (mediators named ScaleMediator.<i>.layer1.*); "
                 "convert it with tools/upgrade_model.py")
        if self.version != VERSION:
            fail("version", "expected %d, got %r" % (VERSION, self.version))
        if self.precision != "fp32":
            fail("precision", "only 'fp32' is produced by these tools, got %r" % self.precision)
        if self.backbone not in BACKBONES:
            fail("backbone", "must be one of %s, got %r" % (", ".join(BACKBONES), self.backbone))
        if len(self.stage_planes) != 4:
            fail("stage_planes", "needs 4 entries")
        if len(self.decoder_tail) != 2:
            fail("decoder_tail", "needs 2 entries")
        widths = {"stem_width": [self.stem_width], "stage_planes": self.stage_planes,
                  "latent": [self.latent], "decoder_tail": self.decoder_tail,
                  "head_width": [self.head_width]}
        for key, values in widths.items():
            for v in values:
                if not isinstance(v, int) or v <= 0 or v % 4:
                    fail(key, "every width must be a positive multiple of 4, got %r" % (v,))
        for key in ("input_h", "input_w"):
            v = getattr(self, key)
            if not isinstance(v, int) or v <= 0 or v % 32:
                fail(key, "must be a positive multiple of 32, got %r" % (v,))
        if not isinstance(self.num_classes, int) or not 1 <= self.num_classes <= 255:
            fail("num_classes", "must be 1..255, got %r" % (self.num_classes,))
        if len(self.class_names) != self.num_classes:
            fail("class_names", "has %d entries for %d classes"
                 % (len(self.class_names), self.num_classes))
        if len(self.mean) != 3:
            fail("mean", "needs 3 entries")
        if len(self.std) != 3 or any(s <= 0 for s in self.std):
            fail("std", "needs 3 positive entries")

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        order = ["format", "version", "precision", "backbone", "stem_width", "stage_planes",
                 "latent", "decoder_tail", "head_width", "num_classes", "input_h", "input_w",
                 "mean", "std", "class_names"]
        return {k: d[k] for k in order}

    def to_json(self) -> str:
        return json.dumps(self.to_dict())

    @classmethod
    def from_dict(cls, d: dict) -> "ModelConfig":
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError("config key '%s': unknown" % unknown[0])
        return cls(**d)

    @classmethod
    def from_json(cls, text: str) -> "ModelConfig":
        return cls.from_dict(json.loads(text))

    def replace(self, **changes) -> "ModelConfig":
        """A copy with changes; class names follow num_classes unless given."""
        d = self.to_dict()
        if "num_classes" in changes and "class_names" not in changes:
            d["class_names"] = []
        d.update(changes)
        return ModelConfig.from_dict(d)
