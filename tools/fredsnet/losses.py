# SPDX-License-Identifier: Apache-2.0
"""FreDSNet's joint training loss (paper, section "Loss functions").

L = a1 L_seg + a2 L_dep + a3 L_mar + a4 L_obj with a = [9, 14, 0.01, 5]:
- L_seg: cross entropy with per-class weights (against class imbalance);
- L_dep: adaptive reverse Huber (berHu) on the depth error plus berHu on the errors of the
  Sobel x and y gradients; each threshold c is 20 % of the batch's largest absolute error;
- L_mar: mean of the squared differences of the batch's largest and smallest depths;
- L_obj: mean over classes of the L1 distance between per-class depth maps (the depth kept
  where that class is labelled, zero elsewhere), ground truth labels for the target and the
  predicted labels for the prediction, so a wrong boundary costs depth too.
Pixels without valid ground-truth depth take no part in the depth terms. With unknown_class
set (train.py sets 0), pixels labelled unknown (unlabelled parts of real datasets, all of a
depth-only dataset such as 3D60) take no part in L_obj either, instead of asking for their
depth in the unknown class's map; scenegen data has no unknown pixels, so it changes nothing
there. When no pixel of the batch has a class of positive weight, L_seg is 0 rather than the
0/0 (NaN) of a weighted mean.
"""

import math
from typing import Dict, Optional, Sequence

import numpy as np
import torch
import torch.nn.functional as F

PAPER_ALPHA = (9.0, 14.0, 0.01, 5.0)
HUBER_FRACTION = 0.2


def class_weights(frequencies: Sequence[float], ignore: Sequence[int] = (0,)) -> torch.Tensor:
    """1 / ln(1.02 + f): bounded (<= 50) for rare classes, ~1.4 for one covering half the
    image; 0 for classes that never occur or are ignored, so they cannot pull the logits."""
    w = np.array([1.0 / math.log(1.02 + f) if f > 0 else 0.0 for f in frequencies])
    for c in ignore:
        w[c] = 0.0
    return torch.tensor(w, dtype=torch.float32)


def berhu(e: torch.Tensor, c: torch.Tensor) -> torch.Tensor:
    """Reverse Huber of |e| with threshold c (elementwise)."""
    a = e.abs()
    return torch.where(a <= c, a, (a * a + c * c) / (2.0 * c))


def adaptive_berhu(e: torch.Tensor, valid: torch.Tensor) -> torch.Tensor:
    """Mean berHu over valid elements, c = 20 % of their largest |e| (not differentiated)."""
    if not bool(valid.any()):
        return e.sum() * 0.0
    ev = e[valid]
    c = (HUBER_FRACTION * ev.detach().abs().max()).clamp_min(1e-6)
    return berhu(ev, c).mean()


_SOBEL_X = torch.tensor([[-1.0, 0.0, 1.0], [-2.0, 0.0, 2.0], [-1.0, 0.0, 1.0]])


def sobel(depth: torch.Tensor):
    """(gx, gy) of [N,1,H,W]; columns wrap around (the panorama is closed horizontally),
    rows replicate at the poles."""
    x = F.pad(depth, (1, 1, 0, 0), mode="circular")
    x = F.pad(x, (0, 0, 1, 1), mode="replicate")
    kx = _SOBEL_X.to(depth).view(1, 1, 3, 3)
    ky = _SOBEL_X.t().contiguous().to(depth).view(1, 1, 3, 3)
    return F.conv2d(x, kx), F.conv2d(x, ky)


def _neighbourhood_valid(valid: torch.Tensor) -> torch.Tensor:
    """True where all 3x3 neighbours (with the same wrap) are valid."""
    inv = (~valid).to(torch.float32)
    inv = F.pad(inv, (1, 1, 0, 0), mode="circular")
    inv = F.pad(inv, (0, 0, 1, 1), mode="replicate")
    return F.max_pool2d(inv, 3, stride=1) == 0


class JointLoss:
    def __init__(self, weights: torch.Tensor, alpha: Sequence[float] = PAPER_ALPHA,
                 unknown_class: Optional[int] = None):
        self.weights = weights
        self.alpha = tuple(float(a) for a in alpha)
        self.unknown_class = unknown_class

    def __call__(self, depth: torch.Tensor, logits: torch.Tensor, gt_depth: torch.Tensor,
                 gt_labels: torch.Tensor) -> Dict[str, torch.Tensor]:
        """depth [N,1,H,W], logits [N,C,H,W], gt_depth [N,1,H,W] (NaN or <= 0 invalid),
        gt_labels [N,H,W] int64. Returns the terms and 'total'."""
        valid = torch.isfinite(gt_depth) & (gt_depth > 0)
        gt = torch.where(valid, gt_depth, torch.zeros_like(gt_depth))

        w = self.weights.to(logits)
        if bool((w[gt_labels] > 0).any()):
            seg = F.cross_entropy(logits, gt_labels, weight=w)
        else:
            seg = logits.sum() * 0.0

        dep = adaptive_berhu(depth - gt, valid)
        gx, gy = sobel(depth)
        tx, ty = sobel(gt)
        gvalid = _neighbourhood_valid(valid)
        if bool(gvalid.any()):
            ex, ey = (gx - tx)[gvalid], (gy - ty)[gvalid]
            c2 = (HUBER_FRACTION * torch.cat([ex, ey]).detach().abs().max()).clamp_min(1e-6)
            dep = dep + berhu(ex, c2).mean() + berhu(ey, c2).mean()

        if bool(valid.any()):
            pv, tv = depth[valid], gt[valid]
            mar = ((tv.max() - pv.max()) ** 2 + (tv.min() - pv.min()) ** 2) / 2.0
        else:
            mar = depth.sum() * 0.0

        num_classes = logits.shape[1]
        pred_labels = logits.detach().argmax(dim=1, keepdim=True)
        gt_l = gt_labels.unsqueeze(1)
        if self.unknown_class is None:
            known = torch.ones_like(gt_l, dtype=torch.bool)
        else:
            known = gt_l != self.unknown_class
        vf = (valid & known).to(depth.dtype)
        obj = depth.sum() * 0.0
        for c in range(num_classes):
            pred_c = depth * (pred_labels == c).to(depth.dtype) * vf
            gt_c = gt * ((gt_l == c) & known).to(depth.dtype)
            obj = obj + (pred_c - gt_c).abs().mean()
        obj = obj / num_classes

        a = self.alpha
        total = a[0] * seg + a[1] * dep + a[2] * mar + a[3] * obj
        return {"total": total, "seg": seg, "dep": dep, "mar": mar, "obj": obj}
