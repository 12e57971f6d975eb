# SPDX-License-Identifier: Apache-2.0
"""A deterministic smooth RGB test image, no files needed."""

import numpy as np


def smooth_rgb(h: int, w: int, seed: int, waves: int = 6, noise: float = 0.02) -> np.ndarray:
    """(h, w, 3) float32 in [0, 1]: random low-frequency sinusoids plus a little noise.

    Frequencies are whole cycles per image, so the picture wraps seamlessly left-right
    and top-bottom like the torus the circular convolutions assume.
    """
    rng = np.random.default_rng(seed)
    y = np.arange(h, dtype=np.float64)[:, None] / h
    x = np.arange(w, dtype=np.float64)[None, :] / w
    img = np.zeros((h, w, 3))
    for c in range(3):
        for _ in range(waves):
            fy, fx = rng.integers(0, 4), rng.integers(1, 5)
            phase = rng.uniform(0, 2 * np.pi)
            img[:, :, c] += rng.uniform(0.3, 1.0) * np.sin(2 * np.pi * (fy * y + fx * x) + phase)
        lo, hi = img[:, :, c].min(), img[:, :, c].max()
        img[:, :, c] = (img[:, :, c] - lo) / (hi - lo)
    img = 0.05 + 0.9 * img + rng.normal(0.0, noise, img.shape)
    return np.clip(img, 0.0, 1.0).astype(np.float32)
