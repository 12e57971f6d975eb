# SPDX-License-Identifier: Apache-2.0
"""FreDSNet building blocks (docs/FREDSNET.md, "Building blocks").

Module and attribute names are the checkpoint's state_dict prefixes, and the unused
modules the published checkpoint carries are kept, so that it loads with strict=True.
Each block can list the tensor names its forward pass actually reads (`used_names`),
which is what a panonav model file stores.
"""

from typing import List

import torch
import torch.nn as nn
import torch.nn.functional as F


def bn_names(prefix: str) -> List[str]:
    return [prefix + s for s in ("weight", "bias", "running_mean", "running_var")]


def down(x: torch.Tensor) -> torch.Tensor:
    return F.interpolate(x, scale_factor=0.5, mode="bilinear", align_corners=False)


def up(x: torch.Tensor) -> torch.Tensor:
    return F.interpolate(x, scale_factor=2.0, mode="bilinear", align_corners=False)


def up_aligned(x: torch.Tensor, scale: int) -> torch.Tensor:
    if scale == 1:
        return x
    return F.interpolate(x, scale_factor=float(scale), mode="bilinear", align_corners=True)


def circular_pad(x: torch.Tensor, p: int) -> torch.Tensor:
    """Wraps both axes: the equirectangular image is treated as a torus, top row next to
    the bottom row as well as left column next to right."""
    if p == 0:
        return x
    return F.pad(x, (p, p, p, p), mode="circular")


class Upsample2(nn.Module):
    """Parameter-free slot, so that the decoder's U1/U2 Sequentials keep index 2."""

    def forward(self, x):
        return up(x)


class UpsampleAligned(nn.Module):
    """upAC(s) as a module: the authors' mediators are Sequential(WConv, Upsample), so their
    tensors carry the Sequential's index (ScaleMediator.<i>.0.layer1.*)."""

    def __init__(self, scale: int):
        super().__init__()
        self.scale = scale

    def forward(self, x):
        return up_aligned(x, self.scale)


class CircConv(nn.Module):
    def __init__(self, cin: int, cout: int, act: str, bn: bool, k: int):
        super().__init__()
        if act not in ("prelu", "relu", "none"):
            raise ValueError("act %r" % act)
        self.act, self.use_bn, self.k = act, bn, k
        self.Conv = nn.Conv2d(cin, cout, k, padding=0, bias=True)
        # Owned even when unused: the checkpoint has them.
        self.bn = nn.BatchNorm2d(cout)
        self.prelu = nn.PReLU(cout)

    def forward(self, x):
        x = self.Conv(circular_pad(x, self.k // 2))
        if self.use_bn:
            x = self.bn(x)
        if self.act == "prelu":
            x = self.prelu(x)
        elif self.act == "relu":
            x = F.relu(x)
        return x

    def used_names(self, prefix: str) -> List[str]:
        names = [prefix + "Conv.weight", prefix + "Conv.bias"]
        if self.use_bn:
            names += bn_names(prefix + "bn.")
        if self.act == "prelu":
            names.append(prefix + "prelu.weight")
        return names


class WConv(nn.Module):
    """Bottleneck of three circular convs: 1x1 in->in/4, 3x3, 1x1 in/4->out."""

    def __init__(self, cin: int, cout: int, act: str = "prelu", bn: bool = True):
        super().__init__()
        mid = cin // 4
        self.layer1 = nn.Sequential(
            CircConv(cin, mid, act, bn, 1), nn.Dropout(),
            CircConv(mid, mid, act, bn, 3), nn.Dropout(),
            CircConv(mid, cout, act, bn, 1))

    def forward(self, x):
        return self.layer1(x)

    def used_names(self, prefix: str) -> List[str]:
        names = []
        for i in (0, 2, 4):
            names += self.layer1[i].used_names("%slayer1.%d." % (prefix, i))
        return names


class Spectra(nn.Module):
    """Global branch: 1x1 conv in the 2-D real spectrum of the features."""

    def __init__(self, c: int):
        super().__init__()
        m = c // 2
        self.inConv = nn.Sequential(nn.Conv2d(c, m, 1), nn.BatchNorm2d(m), nn.PReLU(m))
        self.midConv = nn.Sequential(nn.Conv2d(m, m, 1), nn.BatchNorm2d(m), nn.PReLU(m))
        # One module under two names, as in the checkpoint (S.AF1 is S.inConv.2).
        self.AF1 = self.inConv[2]
        self.AF2 = self.midConv[2]
        self.outConv = nn.Conv2d(m, c, 1)

    def forward(self, x):
        a = self.AF1(self.inConv[1](self.inConv[0](x)))
        # The spectral branch runs in float32 even under mixed precision (train.py --amp): the
        # low frequencies sum a whole feature map and would overflow float16, torch.complex
        # has no bfloat16 kernel, and cuFFT takes float16 only at power-of-two sizes. Without
        # autocast, a.float() is `a` itself and the results are unchanged.
        with torch.autocast(device_type=a.device.type, enabled=False):
            a = a.float()
            spec = torch.fft.rfft2(a)
            half = spec.shape[-1]
            # Real and imaginary parts side by side on the width axis: the same 1x1 weights
            # then act on both.
            g = torch.cat([spec.real, spec.imag], dim=-1)
            g = self.AF2(self.midConv[1](self.midConv[0](g)))
            spec = torch.complex(g[..., :half], g[..., half:])
            y = torch.fft.irfft2(spec) + a
        return self.outConv(y)

    def used_names(self, prefix: str) -> List[str]:
        return ([prefix + "inConv.0.weight", prefix + "inConv.0.bias"]
                + bn_names(prefix + "inConv.1.") + [prefix + "AF1.weight"]
                + [prefix + "midConv.0.weight", prefix + "midConv.0.bias"]
                + bn_names(prefix + "midConv.1.") + [prefix + "AF2.weight"]
                + [prefix + "outConv.weight", prefix + "outConv.bias"])


class FastFC(nn.Module):
    """Fast Fourier convolution: local half with 3x3 convs, global half with Spectra."""

    def __init__(self, c: int):
        super().__init__()
        h = c // 2
        self.half = h
        self.conv_ll = nn.Conv2d(h, h, 3, padding=1)
        self.conv_lg = nn.Conv2d(h, h, 3, padding=1)
        self.conv_gl = nn.Conv2d(h, h, 3, padding=1)
        self.conv_gg = Spectra(h)
        self.AF1 = nn.PReLU(h)
        self.AF2 = nn.PReLU(h)
        # One PReLU under two names (F.AF1 is F.bnaf1.1), as in the checkpoint.
        self.bnaf1 = nn.Sequential(nn.BatchNorm2d(h), self.AF1)
        self.bnaf2 = nn.Sequential(nn.BatchNorm2d(h), self.AF2)

    def forward(self, x):
        loc, glo = x[:, :self.half], x[:, self.half:]
        out_loc = self.bnaf1(self.conv_ll(loc) + self.conv_gl(glo)) + loc
        out_glo = self.bnaf2(self.conv_gg(glo) + self.conv_lg(loc)) + glo
        return torch.cat([out_loc, out_glo], dim=1)

    def used_names(self, prefix: str) -> List[str]:
        names = []
        for conv in ("conv_ll", "conv_lg", "conv_gl"):
            names += [prefix + conv + ".weight", prefix + conv + ".bias"]
        names += self.conv_gg.used_names(prefix + "conv_gg.")
        names += bn_names(prefix + "bnaf1.0.") + [prefix + "bnaf1.1.weight"]
        names += bn_names(prefix + "bnaf2.0.") + [prefix + "bnaf2.1.weight"]
        return names


class FourierBlock(nn.Module):
    def __init__(self, c: int):
        super().__init__()
        self.block = nn.Sequential(FastFC(c))

    def forward(self, x):
        return self.block(x)

    def used_names(self, prefix: str) -> List[str]:
        return self.block[0].used_names(prefix + "block.0.")
