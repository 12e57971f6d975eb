# SPDX-License-Identifier: Apache-2.0
"""Augmentation that keeps an equirectangular panorama a valid panorama.

A horizontal circular shift is a turn of the camera about its vertical axis and a left-right
mirror is the mirrored room: both keep depth and labels exact. Colour changes touch the RGB
only. Vertical flips or crops are not used: they would move the horizon, which the free-space
geometry relies on.

The random choices of one sample are drawn first (`draw_params`, from any source of uniform
numbers) and applied separately (`apply_params`), so that the training data pipeline can
draw them from a per-sample seed in a loader worker while `augment_batch` keeps drawing from
one torch generator in the order it always has.
"""

from typing import Callable, NamedTuple, Optional, Tuple

import torch


class AugmentParams(NamedTuple):
    shift: int                  # columns rolled to the right
    mirror: bool                # left-right flip after the roll
    # saturation, contrast, gain R, gain G, gain B, brightness (None: no colour change)
    jitter: Optional[Tuple[float, float, float, float, float, float]]


def draw_params(randint: Callable[[int], int], uniform: Callable[[], float], width: int,
                colour: float) -> AugmentParams:
    """randint(n) in [0, n) and uniform() in [0, 1); draws in a fixed order."""
    shift = int(randint(width))
    mirror = bool(uniform() < 0.5)
    jitter = None
    if colour > 0:
        jitter = tuple(1.0 + (float(uniform()) * 2.0 - 1.0) * colour for _ in range(6))
    return AugmentParams(shift, mirror, jitter)


def apply_params(rgb: torch.Tensor, depth: torch.Tensor, labels: torch.Tensor,
                 p: AugmentParams):
    """One sample: rgb [3,H,W] in [0,1], depth [1,H,W], labels [H,W]."""
    r, d, lab = (torch.roll(t, shifts=p.shift, dims=-1) for t in (rgb, depth, labels))
    if p.mirror:
        r, d, lab = (torch.flip(t, dims=(-1,)) for t in (r, d, lab))
    if p.jitter is not None:
        r = apply_jitter(r, p.jitter)
    return r, d, lab


def augment_batch(rgb: torch.Tensor, depth: torch.Tensor, labels: torch.Tensor,
                  gen: torch.Generator, colour: float = 0.2):
    """rgb [N,3,H,W] in [0,1], depth [N,1,H,W], labels [N,H,W]; returns augmented copies."""
    n, _, _, w = rgb.shape

    def randint(k):
        return int(torch.randint(0, k, (1,), generator=gen))

    def uniform():
        return float(torch.rand((), generator=gen))

    out_rgb, out_depth, out_labels = [], [], []
    for i in range(n):
        p = draw_params(randint, uniform, w, colour)
        r, d, lab = apply_params(rgb[i], depth[i], labels[i], p)
        out_rgb.append(r)
        out_depth.append(d)
        out_labels.append(lab)
    return torch.stack(out_rgb), torch.stack(out_depth), torch.stack(out_labels)


def apply_jitter(rgb: torch.Tensor, f) -> torch.Tensor:
    """Saturation, contrast, per-channel gain and brightness factors f (draw_params order)."""
    sat, con, g_r, g_g, g_b, bri = f
    grey = rgb.mean(dim=0, keepdim=True)
    x = grey + (rgb - grey) * sat                 # saturation
    x = (x - x.mean()) * con + x.mean()           # contrast
    gains = torch.tensor([g_r, g_g, g_b]).view(3, 1, 1) ** 0.5
    x = x * bri * gains                           # brightness and white balance
    return x.clamp(0.0, 1.0)


def jitter_colour(rgb: torch.Tensor, gen: torch.Generator, strength: float) -> torch.Tensor:
    """Brightness, contrast, saturation and per-channel gain, each within +-strength."""
    f = tuple(1.0 + (float(torch.rand((), generator=gen)) * 2.0 - 1.0) * strength
              for _ in range(6))
    return apply_jitter(rgb, f)
