#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Checks a running daemon's live view from outside, as a browser and a fleet scraper see it
(scripts/check-web.sh runs it in CI against `panonav run` on the sample frames):

- /healthz answers 200;
- /metrics parses with prometheus_client's own parser (an implementation independent of ours),
  and has the counters, the health gauges and a latency histogram whose buckets add up;
- /sectors.json is the scan document with its sequence;
- /stream.mjpg yields several whole JPEG parts;
- headless Chromium loads / and its screenshot shows the overlay where the page says it drew
  it, matching /overlay.jpg (the page's title reports the image's rectangle).

Usage: check_web_view.py URL --chromium PATH --out DIR
"""
import argparse
import io
import json
import os
import re
import subprocess
import sys
import time
import urllib.error
import urllib.request

import numpy as np
from PIL import Image
from prometheus_client.parser import text_string_to_metric_families


def get(url, timeout=10, patience=10.0):
    """GET, waiting out 503 (no scan or overlay yet, right after start) for `patience` s."""
    deadline = time.time() + patience
    while True:
        try:
            with urllib.request.urlopen(url, timeout=timeout) as r:
                return r.status, r.headers.get("Content-Type", ""), r.read()
        except urllib.error.HTTPError as e:
            if e.code != 503 or time.time() > deadline:
                raise
            time.sleep(0.25)


def check_metrics(base):
    status, ctype, body = get(base + "metrics")
    assert status == 200 and ctype.startswith("text/plain; version=0.0.4"), (status, ctype)
    families = {f.name: f for f in text_string_to_metric_families(body.decode())}
    for name in ("panonav_frames_captured", "panonav_frames_inferred", "panonav_frames_dropped",
                 "panonav_scans_sent", "panonav_can_errors", "panonav_fault",
                 "panonav_latency_seconds", "panonav_build_info"):
        assert name in families, "metric %s missing; have %s" % (name, sorted(families))
    inferred = families["panonav_frames_inferred"].samples[0].value
    assert inferred > 0, "no frame inferred"
    hist = families["panonav_latency_seconds"]
    assert hist.type == "histogram", hist.type
    buckets = [(s.labels["le"], s.value) for s in hist.samples if s.name.endswith("_bucket")]
    counts = [v for _, v in buckets]
    assert counts == sorted(counts), "histogram buckets not cumulative: %s" % buckets
    count = [s.value for s in hist.samples if s.name.endswith("_count")][0]
    assert buckets[-1] == ("+Inf", count), (buckets[-1], count)
    print("metrics: %d families, %d frames inferred, latency histogram of %d scans"
          % (len(families), inferred, count))


def check_stream(base, parts_wanted=3):
    with urllib.request.urlopen(base + "stream.mjpg", timeout=10) as r:
        ctype = r.headers.get("Content-Type", "")
        assert ctype.startswith("multipart/x-mixed-replace; boundary="), ctype
        boundary = ctype.split("boundary=")[1].encode()
        data = b""
        parts = []
        deadline = time.time() + 20
        while len(parts) < parts_wanted and time.time() < deadline:
            data += r.read1(65536)
            while True:
                m = re.search(b"--" + boundary + b"\r\nContent-Type: image/jpeg\r\n"
                              b"Content-Length: (\\d+)\r\n\r\n", data)
                if not m or len(data) < m.end() + int(m.group(1)):
                    break
                jpeg = data[m.end():m.end() + int(m.group(1))]
                Image.open(io.BytesIO(jpeg)).load()  # a whole, decodable JPEG
                parts.append(jpeg)
                data = data[m.end() + int(m.group(1)):]
    assert len(parts) >= parts_wanted, "the stream gave %d parts" % len(parts)
    print("stream: %d JPEG parts of %s bytes" % (len(parts), [len(p) for p in parts]))


def check_browser(base, chromium, out):
    shot = os.path.join(out, "web_view.png")
    common = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
              "--window-size=1600,1200", "--virtual-time-budget=4000"]
    dom = subprocess.run(common + ["--dump-dom", base], capture_output=True, text=True,
                         timeout=120).stdout
    m = re.search(r"<title>panonav overlay (\d+)x(\d+) at (\d+),(\d+) size (\d+)x(\d+)</title>", dom)
    assert m, "the page never showed an overlay; title: %s" % re.findall(r"<title>.*?</title>", dom)
    nw, nh, x, y, w, h = map(int, m.groups())
    subprocess.run(common + ["--screenshot=" + shot, base], capture_output=True, timeout=120,
                   check=True)
    page = np.asarray(Image.open(shot).convert("RGB"), dtype=np.float32)
    _, _, body = get(base + "overlay.jpg")
    ref = Image.open(io.BytesIO(body)).convert("RGB")
    assert ref.size == (nw, nh), (ref.size, nw, nh)
    crop = page[y:y + h, x:x + w]
    assert crop.shape[:2] == (h, w), "the overlay lies outside the screenshot"
    ref = np.asarray(ref.resize((w, h)), dtype=np.float32)
    diff = float(np.abs(crop - ref).mean())
    # Another frame of the same loop differs in its panorama and plot, not in its layout; a
    # page without the image (white) or a broken one differs by far more.
    blank = float(np.abs(255.0 - ref).mean())
    print("browser: overlay %dx%d drawn at %d,%d as %dx%d; mean difference to /overlay.jpg %.1f "
          "(a blank page: %.1f); screenshot %s" % (nw, nh, x, y, w, h, diff, blank, shot))
    assert diff < 0.5 * blank, "the screenshot does not show the overlay"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("url")
    ap.add_argument("--chromium", default="chromium")
    ap.add_argument("--out", default=".")
    a = ap.parse_args()
    base = a.url if a.url.endswith("/") else a.url + "/"
    status, _, body = get(base + "healthz")
    assert status == 200, status
    check_metrics(base)
    doc = json.loads(get(base + "sectors.json")[2])
    assert len(doc["sectors"]) == 72 and "sequence" in doc, doc.keys()
    print("sectors.json: %d sectors, sequence %d" % (len(doc["sectors"]), doc["sequence"]))
    check_stream(base)
    check_browser(base, a.chromium, a.out)
    print("web view: every check passed")


if __name__ == "__main__":
    try:
        main()
    except AssertionError as e:
        print("web view check failed: %s" % e, file=sys.stderr)
        sys.exit(1)
