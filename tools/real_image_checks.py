#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Checks of a model on real panoramas that have no ground truth (docs/MODEL_CARD.md, "Real
images"; issue 16). Runs `panonav infer` and `panonav sectors --json` on every panorama of a
folder and reports, per image and over all of them:

- floor_height_cv: the camera height that each floor-labelled pixel below the horizon implies
  (its depth times the sine of its ray's depression) is the same for every pixel of a flat
  floor; the coefficient of variation (standard deviation over mean) measures how far the depth
  and labels are from that. Scale-free: a depth map off by a constant factor scores the same.
- sector agreement: where a sector has both a floor-boundary range (geometry from the mount) and
  a depth-derived obstacle range, how often they agree within 25 %, and the median of
  |log(depth / boundary)|.
- floor_fraction, obstacles nearer than 0.3 m, unknown sectors and the depth scale fitted from
  the floor (what free space reports).

With --overlays DIR it draws each panorama's labels (class colours) and depth (a colour map over
its range) one above the other. The panorama's own pixels are not drawn: the real panoramas
may not be copied (see their SOURCES file), the model's outputs may be shown.

Usage: /usr/bin/python3 tools/real_image_checks.py MODEL [--images DIR] [--panonav BIN]
           [--json FILE] [--overlays DIR] [--label TEXT]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

FLOOR = 9
AGREE_RATIO = 1.25
# The mounts the real panoramas were taken at (docs/SECTORS.md, "Real panoramas"): the 360SD-Net
# authors' rig at 1.3 m whose body fills the view below 70 degrees of depression, tripods of
# unknown height elsewhere (1.6 m).
MOUNTS = {"captured_": "mount_height = 1.3\nself_mask_depression_deg = 70\n"}
DEFAULT_MOUNT = "mount_height = 1.6\n"


def depression(height, width):
    """Per-pixel depression angle in radians (positive below the horizon), H x W."""
    v = np.arange(height, dtype=np.float64)
    elevation = math.pi / 2 - math.pi * (v + 0.5) / height
    return np.repeat((-elevation)[:, None], width, axis=1)


def floor_height_cv(depth, labels, min_depression_deg=3.0, min_pixels=50):
    """Coefficient of variation of d sin(depression) over floor pixels; NaN with too few."""
    dep = depression(*depth.shape)
    ok = (labels == FLOOR) & np.isfinite(depth) & (depth > 0) & (dep > math.radians(min_depression_deg))
    if ok.sum() < min_pixels:
        return float("nan")
    h = depth[ok] * np.sin(dep[ok])
    return float(np.std(h) / np.mean(h))


def sector_agreement(sectors):
    """(fraction within AGREE_RATIO, median |log ratio|, pairs) over sectors with both ranges."""
    logs = []
    for s in sectors:
        b, d = s.get("boundary_m"), s.get("depth_obstacle_m")
        if b is None or d is None or not (b > 0 and d > 0):
            continue
        logs.append(abs(math.log(d / b)))
    if not logs:
        return float("nan"), float("nan"), 0
    logs = np.array(logs)
    return float(np.mean(logs <= math.log(AGREE_RATIO))), float(np.median(logs)), int(logs.size)


def read_labels(path):
    from PIL import Image  # only the file readers need PIL

    with Image.open(path) as im:
        return np.array(im, dtype=np.uint8)


def check_image(panonav, model, image, work):
    name = os.path.splitext(os.path.basename(image))[0]
    out = os.path.join(work, name)
    conf = os.path.join(work, name + ".conf")
    mount = next((m for prefix, m in MOUNTS.items() if name.startswith(prefix)), DEFAULT_MOUNT)
    with open(conf, "w", encoding="utf-8") as f:
        f.write(mount)
    run = subprocess.run([panonav, "infer", model, image, "--out", out, "--threads", "2"],
                         capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"{image}: panonav infer failed: {run.stderr.strip()}")
    depth_npy = os.path.join(out, "depth.npy")
    labels_png = os.path.join(out, "labels.png")
    run = subprocess.run([panonav, "sectors", depth_npy, labels_png, "--config", conf, "--json"],
                         capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"{image}: panonav sectors failed: {run.stderr.strip()}")
    scan = json.loads(run.stdout)
    depth = np.load(depth_npy).astype(np.float64)
    labels = read_labels(labels_png)
    agree, med_log, pairs = sector_agreement(scan["sectors"])
    obstacles = [s["range_m"] for s in scan["sectors"] if s["state"] == "obstacle"]
    return {
        "name": name,
        "floor_height_cv": floor_height_cv(depth, labels),
        "sector_agreement": agree,
        "sector_median_abs_log_ratio": med_log,
        "sector_pairs": pairs,
        "floor_fraction": float(np.mean(labels == FLOOR)),
        "obstacles_under_0_3m": int(sum(1 for r in obstacles if r < 0.3)),
        "unknown_sectors": int(sum(1 for s in scan["sectors"] if s["state"] == "unknown")),
        "sectors": len(scan["sectors"]),
        "depth_scale": scan.get("diagnostics", {}).get("depth_scale"),
    }, depth, os.path.join(out, "semantic.png")


def summarise(rows):
    def mean(key):
        vals = [r[key] for r in rows if r[key] is not None and not math.isnan(r[key])]
        return float(np.mean(vals)) if vals else float("nan")

    return {k: mean(k) for k in ("floor_height_cv", "sector_agreement",
                                 "sector_median_abs_log_ratio", "floor_fraction")}


def draw_overlay(path, depth, semantic_png, title):
    """The class colours `panonav infer` drew (docs/FREDSNET.md palette) above the depth."""
    from PIL import Image, ImageDraw

    with Image.open(semantic_png) as im:
        sem = np.array(im.convert("RGB"), dtype=np.uint8)
    finite = depth[np.isfinite(depth)]
    lo, hi = (np.percentile(finite, 2), np.percentile(finite, 98)) if finite.size else (0, 1)
    t = np.clip((depth - lo) / max(hi - lo, 1e-6), 0, 1)
    t = np.where(np.isfinite(t), t, 0)
    # Near warm, far cool: a three-stop ramp that stays readable in print.
    ramp = np.stack([np.clip(1.5 - 2 * t, 0, 1), np.clip(1 - abs(2 * t - 1), 0, 1),
                     np.clip(2 * t - 0.5, 0, 1)], axis=-1)
    dep = (ramp * 255).astype(np.uint8)
    k = max(1, 512 // depth.shape[1])  # at least 512 wide, so that the caption fits
    sem_im = Image.fromarray(sem).resize((sem.shape[1] * k, sem.shape[0] * k), Image.NEAREST)
    dep_im = Image.fromarray(dep).resize((dep.shape[1] * k, dep.shape[0] * k), Image.NEAREST)
    w, h = sem_im.size
    canvas = Image.new("RGB", (w, 2 * h + 18), (255, 255, 255))
    canvas.paste(sem_im, (0, 18))
    canvas.paste(dep_im, (0, 18 + h))
    ImageDraw.Draw(canvas).text((4, 3), f"{title}  depth {lo:.1f}-{hi:.1f} m (2-98 %)",
                                fill=(0, 0, 0))
    canvas.save(path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("model")
    here = os.path.dirname(os.path.abspath(__file__))
    p.add_argument("--images", default=os.path.join(here, "..", "..", "shared", "data", "real360"))
    p.add_argument("--panonav", default=os.path.join(here, "..", "build", "bin", "panonav"))
    p.add_argument("--json", help="write the per-image and summary figures here")
    p.add_argument("--overlays", help="folder for per-image label and depth overlays")
    p.add_argument("--label", default="", help="text for the overlays' captions")
    a = p.parse_args(argv)
    if not os.path.isdir(a.images):
        p.error(f"--images {a.images}: no such folder")
    images = sorted(os.path.join(a.images, f) for f in os.listdir(a.images)
                    if f.lower().endswith((".png", ".jpg", ".jpeg")))
    if not images:
        p.error(f"--images {a.images}: no PNG or JPEG panoramas in it")
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for image in images:
            row, depth, semantic = check_image(a.panonav, a.model, image, work)
            rows.append(row)
            if a.overlays:
                os.makedirs(a.overlays, exist_ok=True)
                draw_overlay(os.path.join(a.overlays, row["name"] + ".png"), depth, semantic,
                             f"{row['name']} {a.label}".strip())
    summary = summarise(rows)
    print("| image | floor height CV | sectors agreeing | median abs log | floor | < 0.3 m |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print(f"| {r['name']} | {r['floor_height_cv']:.3f} | {r['sector_agreement']:.2f} "
              f"({r['sector_pairs']}) | {r['sector_median_abs_log_ratio']:.3f} | "
              f"{r['floor_fraction']:.2f} | {r['obstacles_under_0_3m']} |")
    print(f"| mean | {summary['floor_height_cv']:.3f} | {summary['sector_agreement']:.2f} | "
          f"{summary['sector_median_abs_log_ratio']:.3f} | {summary['floor_fraction']:.2f} | |")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump({"model": a.model, "images": rows, "summary": summary}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
