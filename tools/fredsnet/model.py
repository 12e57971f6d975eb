# SPDX-License-Identifier: Apache-2.0
"""FreDSNet reference network (docs/FREDSNET.md, "Topology"), widths from ModelConfig."""

from typing import Dict, List

import torch
import torch.nn as nn

from .blocks import CircConv, FourierBlock, Upsample2, UpsampleAligned, WConv, down, up
from .model_config import ModelConfig
from .resnet import ResNet


class FeatureExtractor(nn.Module):
    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.encoder = ResNet(cfg.backbone, cfg.stem_width, cfg.stage_planes)

    def forward(self, x):
        return self.encoder(x)

    def used_names(self, prefix: str) -> List[str]:
        return self.encoder.used_names(prefix + "encoder.")


class Encoder(nn.Module):
    def __init__(self, cfg: ModelConfig):
        super().__init__()
        f = cfg.feature_widths
        for i in range(4):
            setattr(self, "FB%d" % (i + 1), FourierBlock(f[i]))
        for i in range(3):
            setattr(self, "convB%d" % (i + 1), WConv(f[i], f[i + 1]))
        self.convB4 = WConv(f[3], cfg.latent)

    def forward(self, x1, x2, x3, x4):
        f1 = self.FB1(x1)
        f2 = self.FB2(self.convB1(down(f1)) + x2)
        f3 = self.FB3(self.convB2(down(f2)) + x3)
        f4 = self.FB4(self.convB3(down(f3)) + x4)
        return f1, f2, f3, f4, self.convB4(f4)

    def used_names(self, prefix: str) -> List[str]:
        names = []
        for i in range(1, 5):
            names += getattr(self, "FB%d" % i).used_names("%sFB%d." % (prefix, i))
        for i in range(1, 5):
            names += getattr(self, "convB%d" % i).used_names("%sconvB%d." % (prefix, i))
        return names


class Decoder(nn.Module):
    def __init__(self, cfg: ModelConfig):
        super().__init__()
        f = cfg.feature_widths
        d5, d6 = cfg.decoder_tail
        self.convB4 = WConv(cfg.latent, f[3])
        for i in range(3):
            setattr(self, "convB%d" % (i + 1), WConv(f[i + 1], f[i]))
        for i in range(4):
            setattr(self, "FB%d" % (i + 1), FourierBlock(f[i]))
            setattr(self, "alpha%d" % (i + 1), nn.Parameter(torch.ones(1)))
        self.U1 = nn.Sequential(WConv(f[0], d5), Upsample2(), FourierBlock(d5))
        self.U2 = nn.Sequential(WConv(d5, d6), Upsample2(), FourierBlock(d6))

    def forward(self, z, f1, f2, f3, f4):
        # The conv comes before the upsampling.
        d1 = self.FB4(self.convB4(z) + self.alpha4 * f4)
        d2 = self.FB3(up(self.convB3(d1)) + self.alpha3 * f3)
        d3 = self.FB2(up(self.convB2(d2)) + self.alpha2 * f2)
        d4 = self.FB1(up(self.convB1(d3)) + self.alpha1 * f1)
        d5 = self.U1(d4)
        d6 = self.U2(d5)
        return d1, d2, d3, d4, d5, d6

    def used_names(self, prefix: str) -> List[str]:
        names = []
        for i in (4, 3, 2, 1):
            names += getattr(self, "convB%d" % i).used_names("%sconvB%d." % (prefix, i))
            names += getattr(self, "FB%d" % i).used_names("%sFB%d." % (prefix, i))
            names.append("%salpha%d" % (prefix, i))
        for u in ("U1", "U2"):
            seq = getattr(self, u)
            names += seq[0].used_names("%s%s.0." % (prefix, u))
            names += seq[2].used_names("%s%s.2." % (prefix, u))
        return names


class Head(nn.Module):
    """Learned-weighted sum of mediated decoder features, then one circular conv.

    Mediator i is Sequential(WConv, upAC(scales[i])), as in the authors' code, so its
    tensors are ScaleMediator.<i>.0.layer1.*; alphas.0 exists in the checkpoint but M0 is
    added unweighted.
    """

    def __init__(self, widths: List[int], scales: List[int], head: int, act: str):
        super().__init__()
        self.ScaleMediator = nn.ModuleList([
            nn.Sequential(WConv(c, head, act), UpsampleAligned(s))
            for c, s in zip(widths, scales)])
        self.alphas = nn.ParameterList([nn.Parameter(torch.ones(1)) for _ in widths])

    def mix(self, feats):
        s = self.ScaleMediator[0](feats[0])
        for i in range(1, len(feats)):
            s = s + self.alphas[i] * self.ScaleMediator[i](feats[i])
        return s

    def used_names(self, prefix: str) -> List[str]:
        names = []
        for i, m in enumerate(self.ScaleMediator):
            names += m[0].used_names("%sScaleMediator.%d.0." % (prefix, i))
        names += ["%salphas.%d" % (prefix, i) for i in range(1, len(self.alphas))]
        return names


class SemanticSegmentator(Head):
    def __init__(self, cfg: ModelConfig):
        d = cfg.decoder_widths
        super().__init__(d[1:6], [16, 8, 4, 2, 1], cfg.head_width, "relu")
        self.outSemanticConv = CircConv(cfg.head_width, cfg.num_classes, "relu", True, 3)

    def forward(self, feats):
        return self.outSemanticConv(self.mix(feats))

    def used_names(self, prefix: str) -> List[str]:
        return super().used_names(prefix) + self.outSemanticConv.used_names(
            prefix + "outSemanticConv.")


class DepthEstimator(Head):
    def __init__(self, cfg: ModelConfig):
        d = cfg.decoder_widths
        super().__init__(d[3:6], [4, 2, 1], cfg.head_width, "prelu")
        self.outDepthConv = CircConv(cfg.head_width, 1, "relu", False, 3)

    def forward(self, feats):
        return self.outDepthConv(self.mix(feats))

    def used_names(self, prefix: str) -> List[str]:
        return super().used_names(prefix) + self.outDepthConv.used_names(
            prefix + "outDepthConv.")


class FreDSNet(nn.Module):
    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.cfg = cfg
        self.register_buffer("_mean", torch.tensor(cfg.mean).view(1, 3, 1, 1), persistent=False)
        self.register_buffer("_std", torch.tensor(cfg.std).view(1, 3, 1, 1), persistent=False)
        self.feature_extractor = FeatureExtractor(cfg)
        self.Encoder = Encoder(cfg)
        self.Decoder = Decoder(cfg)
        self.SemanticSegmentator = SemanticSegmentator(cfg)
        self.DepthEstimator = DepthEstimator(cfg)

    def forward(self, rgb: torch.Tensor, return_intermediates: bool = False):
        """rgb: [1,3,H,W] in [0,1], H and W multiples of 32.

        Returns (depth [1,1,H,W], logits [1,C,H,W]), both after ReLU; with
        return_intermediates also a dict of named NCHW tensors (x1..x4, f1..f4, z, d1..d6).
        """
        x = (rgb - self._mean) / self._std
        x1, x2, x3, x4 = self.feature_extractor(x)
        f1, f2, f3, f4, z = self.Encoder(x1, x2, x3, x4)
        d = self.Decoder(z, f1, f2, f3, f4)
        logits = self.SemanticSegmentator(list(d[1:6]))
        depth = self.DepthEstimator(list(d[3:6]))
        if not return_intermediates:
            return depth, logits
        named: Dict[str, torch.Tensor] = {"x1": x1, "x2": x2, "x3": x3, "x4": x4,
                                          "f1": f1, "f2": f2, "f3": f3, "f4": f4, "z": z}
        named.update({"d%d" % (i + 1): t for i, t in enumerate(d)})
        return depth, logits, named

    def used_names(self) -> List[str]:
        """State-dict names the forward pass reads, in a stable order."""
        return (self.feature_extractor.used_names("feature_extractor.")
                + self.Encoder.used_names("Encoder.")
                + self.Decoder.used_names("Decoder.")
                + self.SemanticSegmentator.used_names("SemanticSegmentator.")
                + self.DepthEstimator.used_names("DepthEstimator."))
