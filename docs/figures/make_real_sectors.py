# SPDX-License-Identifier: Apache-2.0
# Draws docs/figures/real360_sectors.png (docs/SECTORS.md, "Real panoramas") from the sector
# scans in docs/figures/real360/: per panorama, the scan before issue 17 (above) and now
# (below), seen from above as `panonav sectors --plot` draws one. Only the scans are drawn: the
# panoramas may not be copied into the repository. Run:
# /usr/bin/python3 docs/figures/make_real_sectors.py (needs Pillow).
import json
import math
import os
import statistics

from PIL import Image, ImageDraw, ImageFont

HERE = os.path.dirname(os.path.abspath(__file__))
NAMES = ["captured_hall", "captured_room", "matterport_bedroom_suite", "sun360_hotel_bedroom",
         "sun360_hotel_room", "sun360_living_dining", "sun360_living_room"]
SCALE_M = 4.0  # plot radius: indoor ranges, not the 10 m cap
CELL, PAD, TOP, LEFT = 190, 10, 34, 64
FONT = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
FREE, OBSTACLE, RIM, UNKNOWN = (120, 200, 120), (120, 30, 30), (240, 40, 40), (175, 175, 175)


def load(name, tag):
    with open(os.path.join(HERE, "real360", f"{name}.{tag}.json")) as f:
        return json.load(f)["sectors"]


def plot(d, cx, cy, sectors):
    r_px = CELL / 2 - 6
    for ring in range(1, int(SCALE_M) + 1):
        rr = r_px * ring / SCALE_M
        d.ellipse([cx - rr, cy - rr, cx + rr, cy + rr], outline=(215, 215, 215))
    n = len(sectors)
    for s in sectors:
        # Robot facing up, its left on the left: angle 0 up, counter-clockwise.
        a0 = math.radians(s["angle_deg"]) - math.pi / n
        a1 = a0 + 2 * math.pi / n
        state = s["state"]
        rng = SCALE_M if state != "obstacle" else min(s["range_m"], SCALE_M)
        rr = r_px * rng / SCALE_M
        pts = [(cx, cy)]
        for k in range(5):
            a = a0 + (a1 - a0) * k / 4
            pts.append((cx - rr * math.sin(a), cy - rr * math.cos(a)))
        colour = {"free": FREE, "obstacle": OBSTACLE, "unknown": UNKNOWN}[state]
        d.polygon(pts, fill=colour, outline=colour)
        if state == "obstacle" and s["range_m"] <= SCALE_M:
            d.line(pts[1:], fill=RIM, width=2)
    d.ellipse([cx - 3, cy - 3, cx + 3, cy + 3], fill=(0, 0, 0))
    d.line([(cx, cy), (cx, cy - 12)], fill=(0, 0, 0), width=2)


def summary(sectors):
    obs = [s["range_m"] for s in sectors if s["state"] == "obstacle"]
    near = sum(1 for r in obs if r < 0.3)
    unk = sum(1 for s in sectors if s["state"] == "unknown")
    med = statistics.median(obs) if obs else float("nan")
    return f"under 0.3 m: {near}/72, unknown {unk}\nmedian obstacle {med:.2f} m"


def main():
    width = LEFT + len(NAMES) * (CELL + PAD)
    height = TOP + 2 * (CELL + 40) + 4
    img = Image.new("RGB", (width, height), "white")
    d = ImageDraw.Draw(img)
    f11, f12 = ImageFont.truetype(FONT, 11), ImageFont.truetype(FONT, 12)
    for row, (tag, label) in enumerate((("before", "before"), ("after", "now"))):
        y = TOP + row * (CELL + 40)
        d.text((6, y + CELL / 2), label, fill="black", font=f12, anchor="lm")
        for col, name in enumerate(NAMES):
            x = LEFT + col * (CELL + PAD)
            sectors = load(name, tag)
            plot(d, x + CELL / 2, y + CELL / 2, sectors)
            d.multiline_text((x + CELL / 2, y + CELL + 2), summary(sectors), fill="black",
                             font=f11, anchor="ma", align="center")
            if row == 0:
                d.text((x + CELL / 2, 8), name, fill="black", font=f12, anchor="ma")
    img.save(os.path.join(HERE, "real360_sectors.png"), optimize=True)


if __name__ == "__main__":
    main()
