#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Renders small synthetic equirectangular panoramas of box rooms for the default demo.

The project may not ship the real panoramas of ../shared/data (their licences are for
research use), so the main job runs on these: a rectangular room with a floor, walls, a door,
a window, a ceiling light and a table, ray-cast analytically. Deterministic for a given seed.

    /usr/bin/python3 tools/sample_panorama.py --seed 1 --width 512 --height 256 --out data/room1.png
"""
import argparse
import struct
import zlib

import numpy as np


def write_png(path, rgb):
    """8-bit RGB PNG with zlib, so the tool needs nothing beyond numpy."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(tag, data):
        return (struct.pack(">I", len(data)) + tag + data +
                struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def render(seed, width, height):
    rng = np.random.default_rng(seed)
    lx, ly, lz = rng.uniform(3.5, 7.0), rng.uniform(3.0, 6.0), rng.uniform(2.5, 3.0)
    cam = np.array([rng.uniform(-0.3, 0.3) * lx, rng.uniform(-0.3, 0.3) * ly, 0.8])
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height
    theta = np.pi - 2 * np.pi * u[None, :]  # azimuth, left edge looks backwards
    phi = np.pi / 2 - np.pi * v[:, None]    # elevation
    d = np.stack([np.cos(phi) * np.cos(theta), np.cos(phi) * np.sin(theta),
                  np.sin(phi) * np.ones_like(theta)], axis=-1)

    t = np.full((height, width), np.inf)
    surface = np.zeros((height, width), dtype=np.int32)
    planes = [(2, 0.0, 1), (2, lz, 2), (0, -lx / 2, 3), (0, lx / 2, 4), (1, -ly / 2, 5),
              (1, ly / 2, 6)]
    for axis, value, sid in planes:
        with np.errstate(divide="ignore", invalid="ignore"):
            tt = (value - cam[axis]) / d[..., axis]
        hit = (tt > 1e-6) & (tt < t)
        t = np.where(hit, tt, t)
        surface = np.where(hit, sid, surface)

    # A table: an axis-aligned box, slab test.
    bmin = np.array([rng.uniform(-0.4, 0.1) * lx, rng.uniform(0.1, 0.3) * ly, 0.0])
    bmax = bmin + np.array([1.2, 0.7, 0.75])
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = (bmin - cam) / d
        t1 = (bmax - cam) / d
    tnear = np.max(np.minimum(t0, t1), axis=-1)
    tfar = np.min(np.maximum(t0, t1), axis=-1)
    box = (tnear <= tfar) & (tnear > 0) & (tnear < t)
    t = np.where(box, tnear, t)
    surface = np.where(box, 7, surface)

    p = cam + d * t[..., None]
    base = {1: (150, 110, 80), 2: (235, 235, 230), 3: (190, 180, 160), 4: (170, 185, 195),
            5: (200, 190, 170), 6: (185, 175, 200), 7: (110, 70, 40)}
    img = np.zeros((height, width, 3))
    for sid, colour in base.items():
        img[surface == sid] = colour
    floor = surface == 1
    checker = ((np.floor(p[..., 0] / 0.5) + np.floor(p[..., 1] / 0.5)) % 2 == 0)
    img[floor & checker] *= 0.85
    # A door on wall 3 and a window on wall 4.
    door = (surface == 3) & (np.abs(p[..., 1] - 0.2 * ly) < 0.45) & (p[..., 2] < 2.05)
    img[door] = (120, 80, 50)
    window = (surface == 4) & (np.abs(p[..., 1]) < 0.7) & (p[..., 2] > 0.9) & (p[..., 2] < 2.0)
    img[window] = (215, 230, 245)
    light = (surface == 2) & (np.hypot(p[..., 0], p[..., 1]) < 0.35)
    img[light] = (255, 255, 240)
    shade = 1.0 / (1.0 + 0.04 * t ** 2)
    img = img * (0.55 + 0.45 * shade[..., None])
    img += rng.normal(0.0, 2.0, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--width", type=int, default=512)
    ap.add_argument("--height", type=int, default=256)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    write_png(a.out, render(a.seed, a.width, a.height))


if __name__ == "__main__":
    main()
