# SPDX-License-Identifier: Apache-2.0
"""Augmentation that keeps an equirectangular panorama a valid panorama.

A horizontal circular shift is a turn of the camera about its vertical axis and a left-right
mirror is the mirrored room: both keep depth and labels exact. Colour changes touch the RGB
only. Vertical flips or crops are not used: they would move the horizon, which the free-space
geometry relies on.
"""

import torch


def augment_batch(rgb: torch.Tensor, depth: torch.Tensor, labels: torch.Tensor,
                  gen: torch.Generator, colour: float = 0.2):
    """rgb [N,3,H,W] in [0,1], depth [N,1,H,W], labels [N,H,W]; returns augmented copies."""
    n, _, _, w = rgb.shape
    out_rgb, out_depth, out_labels = [], [], []
    for i in range(n):
        shift = int(torch.randint(0, w, (1,), generator=gen))
        mirror = bool(torch.rand((), generator=gen) < 0.5)
        r, d, lab = rgb[i], depth[i], labels[i]
        r, d, lab = (torch.roll(t, shifts=shift, dims=-1) for t in (r, d, lab))
        if mirror:
            r, d, lab = (torch.flip(t, dims=(-1,)) for t in (r, d, lab))
        if colour > 0:
            r = jitter_colour(r, gen, colour)
        out_rgb.append(r)
        out_depth.append(d)
        out_labels.append(lab)
    return torch.stack(out_rgb), torch.stack(out_depth), torch.stack(out_labels)


def jitter_colour(rgb: torch.Tensor, gen: torch.Generator, strength: float) -> torch.Tensor:
    """Brightness, contrast, saturation and per-channel gain, each within +-strength."""
    def u():
        return 1.0 + (float(torch.rand((), generator=gen)) * 2.0 - 1.0) * strength

    grey = rgb.mean(dim=0, keepdim=True)
    x = grey + (rgb - grey) * u()                 # saturation
    x = (x - x.mean()) * u() + x.mean()           # contrast
    gains = torch.tensor([u(), u(), u()]).view(3, 1, 1) ** 0.5
    x = x * u() * gains                           # brightness and white balance
    return x.clamp(0.0, 1.0)
