# SPDX-License-Identifier: Apache-2.0
"""Random weights for parity fixtures: nothing zero, nothing identity, healthy scales.

Normalisation layers and activations get the distributions of make_parity_fixture's
contract. Convolutions start from Kaiming-normal and are then rescaled once, in forward
order on the fixture's own input, so that each conv's output has a chosen spread (an
LSUV-style calibration). Without it, residual sums and the unnormalised FFT would drift
the scale by orders of magnitude over ~100 layers and the fixture would mostly test
overflow or zeros.
"""

import math

import torch
import torch.nn as nn

from .blocks import Spectra
from .model import FreDSNet

# Depth is ReLU(conv); centring the pre-activation here keeps nearly every pixel
# positive (like metres indoors), so the fixture checks depth values, not ReLU zeros.
DEPTH_MEAN = 2.5


def randomise(model: FreDSNet, seed: int) -> None:
    g = torch.Generator().manual_seed(seed)

    def uniform(t, lo, hi):
        t.copy_(torch.rand(t.shape, generator=g) * (hi - lo) + lo)

    def normal(t, std):
        t.copy_(torch.randn(t.shape, generator=g) * std)

    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, nn.BatchNorm2d):
                normal(m.running_mean, 0.1)
                uniform(m.running_var, 0.5, 1.5)
                uniform(m.weight, 0.5, 1.5)
                normal(m.bias, 0.1)
            elif isinstance(m, nn.PReLU):
                uniform(m.weight, 0.05, 0.5)
            elif isinstance(m, nn.Conv2d):
                fan_in = m.in_channels * m.kernel_size[0] * m.kernel_size[1]
                normal(m.weight, math.sqrt(2.0 / fan_in))
                if m.bias is not None:
                    normal(m.bias, 0.1)
        for name, p in model.named_parameters():
            if "alpha" in name:
                uniform(p, 0.5, 1.5)


def _target_std(conv: nn.Conv2d, spectral: set, x: torch.Tensor) -> float:
    if id(conv) in spectral:
        # The spectrum holds sums over H*W pixels and irfft2 divides by H*W: a spread of
        # sqrt(H*W) here gives the spectral branch a unit-scale contribution in space.
        h, w2 = x.shape[-2], x.shape[-1]
        return math.sqrt(h * (w2 - 2))
    return 1.0


def calibrate(model: FreDSNet, rgb: torch.Tensor) -> None:
    """Rescales every conv (weight and bias together) so its output on rgb has the target
    standard deviation; the forward pass continues on the rescaled output, so the result
    is exactly what the rescaled model computes."""
    spectral = {id(m.midConv[0]) for m in model.modules() if isinstance(m, Spectra)}
    depth_conv = model.DepthEstimator.outDepthConv.Conv
    class_conv = model.SemanticSegmentator.outSemanticConv.Conv

    def hook(conv, inputs, out):
        if conv is class_conv:
            # Per class, zero mean and unit spread: otherwise one class's offset wins the
            # argmax nearly everywhere and the labels test little.
            mean = out.mean(dim=(0, 2, 3))
            s = 1.0 / out.std(dim=(0, 2, 3)).clamp_min(1e-12)
            conv.weight.mul_(s.view(-1, 1, 1, 1))
            conv.bias.sub_(mean).mul_(s)
            return (out - mean.view(1, -1, 1, 1)) * s.view(1, -1, 1, 1)
        std = float(out.std())
        if not math.isfinite(std) or std == 0.0:
            return out
        s = _target_std(conv, spectral, inputs[0]) / std
        conv.weight.mul_(s)
        if conv.bias is not None:
            conv.bias.mul_(s)
        out = out * s
        if conv is depth_conv:
            shift = DEPTH_MEAN - float(out.mean())
            conv.bias.add_(shift)
            out = out + shift
        return out

    handles = [m.register_forward_hook(hook) for m in model.modules()
               if isinstance(m, nn.Conv2d)]
    try:
        model.eval()
        with torch.no_grad():
            model(rgb)
    finally:
        for h in handles:
            h.remove()
