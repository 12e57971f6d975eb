#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Golden data for the camera-frame preprocessing (src/vision/preprocessor.hpp).

Writes tests/fixtures/vision/preprocess/: raw YUYV, NV12 and RGB24 frames (with padded rows),
JPEG frames encoded by PIL, the expected 8-bit RGB of each conversion, the expected float
outputs of each resize, and cases.txt listing them for tests/vision/preprocess_golden_test.cpp.

The reference is written from the definitions, not from the C++ code:
  * YUV -> RGB: BT.601 from Kr = 0.299, Kb = 0.114, limited (Y 16..235, UV 16..240) or full
    range; the Q14 integer coefficients are derived here from those constants, and checked to
    stay within one level of the exact real-valued formula.
  * resize: each axis is a dense weight matrix (output x input) built from the filter's
    definition in float64; the image is Wy @ channel @ Wx.T / 255. When PyTorch is installed the
    bilinear and bicubic matrices are checked against torch.nn.functional.interpolate and the
    area matrix against adaptive_avg_pool2d.
  * JPEG: PIL decodes the same bytes (libjpeg with the default islow IDCT and fancy upsampling).

Usage: /usr/bin/python3 tools/make_vision_fixture.py [output folder]
"""
import io
import os
import sys

import numpy as np
from PIL import Image

KR, KB = 0.299, 0.114
KG = 1.0 - KR - KB
FRACTION_BITS = 14


def yuv_matrix(full_range):
    """Real-valued coefficients (y_offset, y_scale, r_v, g_u, g_v, b_u)."""
    r_v = 2.0 * (1.0 - KR)
    b_u = 2.0 * (1.0 - KB)
    g_u = b_u * KB / KG
    g_v = r_v * KR / KG
    if full_range:
        return 0, 1.0, r_v, g_u, g_v, b_u
    ys, cs = 255.0 / 219.0, 255.0 / 224.0
    return 16, ys, r_v * cs, g_u * cs, g_v * cs, b_u * cs


def yuv_to_rgb(y, u, v, full_range):
    """uint8 arrays of one shape -> (..., 3) uint8, in the documented Q14 integer arithmetic."""
    off, *real = yuv_matrix(full_range)
    ys, rv, gu, gv, bu = [int(round(c * (1 << FRACTION_BITS))) for c in real]
    yl = ys * (y.astype(np.int64) - off)
    du = u.astype(np.int64) - 128
    dv = v.astype(np.int64) - 128
    half = 1 << (FRACTION_BITS - 1)
    r = (yl + rv * dv + half) >> FRACTION_BITS
    g = (yl - gu * du - gv * dv + half) >> FRACTION_BITS
    b = (yl + bu * du + half) >> FRACTION_BITS
    out = np.clip(np.stack([r, g, b], axis=-1), 0, 255).astype(np.uint8)
    # The integer formula stays within one level of the exact one.
    ysr, rvr, gur, gvr, bur = real
    yf = ysr * (y.astype(np.float64) - off)
    exact = np.stack([yf + rvr * dv, yf - gur * du - gvr * dv, yf + bur * du], axis=-1)
    assert np.abs(out - np.clip(np.round(exact), 0, 255)).max() <= 1
    return out


def area_matrix(n_in, n_out):
    w = np.zeros((n_out, n_in))
    scale = n_in / n_out
    for o in range(n_out):
        lo, hi = o * scale, (o + 1) * scale
        for i in range(int(np.floor(lo)), int(np.ceil(hi))):
            w[o, i] = (min(hi, i + 1) - max(lo, i)) / scale
    return w


def bilinear_matrix(n_in, n_out):
    w = np.zeros((n_out, n_in))
    for o in range(n_out):
        x = max((o + 0.5) * n_in / n_out - 0.5, 0.0)  # PyTorch clamps below 0 for linear
        i0 = min(int(np.floor(x)), n_in - 1)
        i1 = min(i0 + 1, n_in - 1)
        t = x - i0
        w[o, i0] += 1.0 - t
        w[o, i1] += t
    return w


def keys_cubic(d, a=-0.75):
    d = abs(d)
    if d <= 1.0:
        return (a + 2.0) * d ** 3 - (a + 3.0) * d ** 2 + 1.0
    if d < 2.0:
        return a * d ** 3 - 5.0 * a * d ** 2 + 8.0 * a * d - 4.0 * a
    return 0.0


def bicubic_matrix(n_in, n_out):
    w = np.zeros((n_out, n_in))
    for o in range(n_out):
        x = (o + 0.5) * n_in / n_out - 0.5
        base = int(np.floor(x))
        t = x - base
        for k in range(-1, 3):
            w[o, min(max(base + k, 0), n_in - 1)] += keys_cubic(t - k)
    return w


def axis_matrix(filt, n_in, n_out):
    if filt == "auto":
        filt = "area" if n_out < n_in else "bilinear"
    return {"area": area_matrix, "bilinear": bilinear_matrix, "bicubic": bicubic_matrix}[filt](
        n_in, n_out)


def resize(rgb, filt, out_w, out_h):
    h, w, _ = rgb.shape
    wy = axis_matrix(filt, h, out_h)
    wx = axis_matrix(filt, w, out_w)
    img = rgb.astype(np.float64) / 255.0
    return np.einsum("oh,hwc,pw->opc", wy, img, wx).astype(np.float32)


def check_against_torch():
    try:
        import torch
        import torch.nn.functional as F
    except ImportError:
        print("PyTorch not installed: skipping the cross-check of the resize matrices")
        return
    rng = np.random.default_rng(7)
    for n_in, n_out in [(13, 5), (7, 19), (32, 8), (1, 3), (38, 16), (22, 33)]:
        x = torch.tensor(rng.random((1, 1, 1, n_in)))
        for mode, fn in [("bilinear", bilinear_matrix), ("bicubic", bicubic_matrix)]:
            want = F.interpolate(x, size=(1, n_out), mode=mode, align_corners=False)
            got = fn(n_in, n_out) @ x.numpy()[0, 0, 0]
            assert np.abs(want.numpy()[0, 0, 0] - got).max() < 1e-9, (mode, n_in, n_out)
        if n_in % n_out == 0:
            want = F.adaptive_avg_pool2d(x, (1, n_out)).numpy()[0, 0, 0]
            assert np.abs(want - area_matrix(n_in, n_out) @ x.numpy()[0, 0, 0]).max() < 1e-9
    print("resize matrices agree with PyTorch")


def test_image(w, h, rng):
    """Smooth gradients, hard edges, saturated patches and noise: every code path gets work."""
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    r = 255.0 * xx / max(w - 1, 1)
    g = 255.0 * yy / max(h - 1, 1)
    b = 127.5 + 127.5 * np.sin(xx * 0.7) * np.cos(yy * 0.5)
    img = np.stack([r, g, b], axis=-1)
    img[h // 4:h // 2, w // 5:w // 2] = [255, 0, 0]
    img[h // 2:, 3 * w // 5:] = [0, 0, 255]
    img += rng.normal(0.0, 12.0, img.shape)
    return np.clip(np.round(img), 0, 255).astype(np.uint8)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "vision",
        "preprocess")
    out = os.path.normpath(out)
    os.makedirs(out, exist_ok=True)
    check_against_torch()
    rng = np.random.default_rng(2026)
    cases = []

    def save(name, array):
        np.save(os.path.join(out, name), array)

    def add(label, fmt, w, h, stride, rng_name, frame, rgb, resizes):
        """Conversion golden plus one float golden per (filter, width, height)."""
        save(f"{label}_rgb.npy", rgb)
        cases.append(f"convert {label} {fmt} {w} {h} {stride} {rng_name} {frame} {label}_rgb.npy")
        for filt, ow, oh in resizes:
            name = f"{label}_{filt}_{ow}x{oh}.npy"
            save(name, resize(rgb, filt, ow, oh))
            cases.append(f"resize {label} {fmt} {w} {h} {stride} {rng_name} {frame} {filt} "
                         f"{ow} {oh} {name}")

    # YUYV 38x22, rows padded from 76 to 80 bytes; random samples cover every clamp.
    w, h, stride = 38, 22, 80
    ys = rng.integers(0, 256, (h, w), dtype=np.uint8)
    us = rng.integers(0, 256, (h, w // 2), dtype=np.uint8)
    vs = rng.integers(0, 256, (h, w // 2), dtype=np.uint8)
    frame = np.full((h, stride), 0xEE, dtype=np.uint8)
    frame[:, 0:2 * w:2] = ys
    frame[:, 1:2 * w:4] = us
    frame[:, 3:2 * w:4] = vs
    save("yuyv_38x22_s80.npy", frame.reshape(-1))
    for full in (False, True):
        rgb = yuv_to_rgb(ys, np.repeat(us, 2, axis=1), np.repeat(vs, 2, axis=1), full)
        rn = "full" if full else "limited"
        resizes = [("auto", 16, 8), ("area", 16, 8), ("bicubic", 16, 8), ("auto", 57, 33),
                   ("auto", 50, 10)] if not full else [("area", 10, 6)]
        add(f"yuyv_{rn}", "yuyv", w, h, stride, rn, "yuyv_38x22_s80.npy", rgb, resizes)

    # NV12 38x21 (odd height: the last chroma row covers one luma row), stride 40.
    w, h, stride = 38, 21, 40
    ch = (h + 1) // 2
    ys = rng.integers(0, 256, (h, w), dtype=np.uint8)
    uv = rng.integers(0, 256, (ch, w), dtype=np.uint8)
    frame = np.full((h + ch, stride), 0xEE, dtype=np.uint8)
    frame[:h, :w] = ys
    frame[h:, :w] = uv
    save("nv12_38x21_s40.npy", frame.reshape(-1))
    up_u = np.repeat(np.repeat(uv[:, 0::2], 2, axis=0), 2, axis=1)[:h]
    up_v = np.repeat(np.repeat(uv[:, 1::2], 2, axis=0), 2, axis=1)[:h]
    for full in (False, True):
        rn = "full" if full else "limited"
        rgb = yuv_to_rgb(ys, up_u, up_v, full)
        add(f"nv12_{rn}", "nv12", w, h, stride, rn, "nv12_38x21_s40.npy", rgb,
            [("auto", 16, 8), ("bilinear", 16, 8)] if not full else [])

    # RGB24 41x23 (odd width), stride 128.
    w, h, stride = 41, 23, 128
    rgb = test_image(w, h, rng)
    frame = np.full((h, stride), 0xEE, dtype=np.uint8)
    frame[:, :3 * w] = rgb.reshape(h, -1)
    save("rgb24_41x23_s128.npy", frame.reshape(-1))
    add("rgb24", "rgb24", w, h, stride, "limited", "rgb24_41x23_s128.npy", rgb,
        [("auto", 16, 8), ("bilinear", 16, 8), ("bicubic", 16, 8), ("auto", 80, 45),
         ("bicubic", 80, 45)])

    # JPEG 70x38 (not a multiple of the MCU), as webcams send it and two other layouts.
    w, h = 70, 38
    src = test_image(w, h, rng)
    jpegs = [("jpeg420", dict(quality=90, subsampling=2), "RGB"),
             ("jpeg422", dict(quality=85, subsampling=1), "RGB"),
             ("jpeg_progressive", dict(quality=90, subsampling=2, progressive=True), "RGB"),
             ("jpeg_gray", dict(quality=90), "L")]
    for label, kwargs, mode in jpegs:
        img = Image.fromarray(src) if mode == "RGB" else Image.fromarray(src).convert("L")
        buf = io.BytesIO()
        img.save(buf, "JPEG", **kwargs)
        data = buf.getvalue()
        with open(os.path.join(out, f"{label}.jpg"), "wb") as f:
            f.write(data)
        decoded = np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))
        add(label, "mjpeg", w, h, 0, "limited", f"{label}.jpg", decoded,
            [("auto", 32, 16)] if label == "jpeg420" else [])

    # A camera-sized pair for the decoder's memory limits (no golden: the test checks only that
    # the progressive one needs allow_progressive_jpeg and that the baseline one decodes).
    yy, xx = np.mgrid[0:960, 0:1920]
    ramp = np.stack([xx * 255 // 1919, yy * 255 // 959, np.full_like(xx, 128)], -1)
    for label, progressive in (("baseline", False), ("progressive", True)):
        Image.fromarray(ramp.astype(np.uint8)).save(
            os.path.join(out, f"jpeg_{label}_1920x960.jpg"), "JPEG", quality=40,
            progressive=progressive)

    with open(os.path.join(out, "cases.txt"), "w") as f:
        f.write("# Written by tools/make_vision_fixture.py. Fields:\n"
                "# convert LABEL FORMAT W H STRIDE RANGE FRAME RGB_GOLDEN\n"
                "# resize  LABEL FORMAT W H STRIDE RANGE FRAME FILTER OUT_W OUT_H FLOAT_GOLDEN\n")
        f.write("\n".join(cases) + "\n")
    print(f"{len(cases)} cases in {out}")


if __name__ == "__main__":
    main()
