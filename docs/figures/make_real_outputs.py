# SPDX-License-Identifier: Apache-2.0
"""Draws docs/figures/real360_outputs.png (models/README.md, "Real panoramas"): for each real
panorama, the labels and depth of one model beside another's, as tools/real_image_checks.py
--overlays draws them. The panoramas' own pixels are not drawn: they may not be copied into the
repository (their SOURCES file); the models' outputs may.

    /usr/bin/python3 tools/real_image_checks.py OLD.safetensors --overlays BEFORE --label old
    /usr/bin/python3 tools/real_image_checks.py NEW.safetensors --overlays AFTER --label new
    /usr/bin/python3 docs/figures/make_real_outputs.py BEFORE AFTER [OUT.png]
"""
import os
import sys

from PIL import Image, ImageDraw

HERE = os.path.dirname(os.path.abspath(__file__))
HALF = 256  # each overlay drawn 256 px wide: the default model's input width


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    before, after = argv[0], argv[1]
    out = argv[2] if len(argv) == 3 else os.path.join(HERE, "real360_outputs.png")
    names = sorted(f for f in os.listdir(before) if f.endswith(".png"))
    missing = [n for n in names if not os.path.exists(os.path.join(after, n))]
    if not names or missing:
        print(f"make_real_outputs: nothing to pair (missing in {after}: {missing})", file=sys.stderr)
        return 1
    tiles = []
    for n in names:
        pair = []
        for folder in (before, after):
            with Image.open(os.path.join(folder, n)) as im:
                k = HALF / im.width
                pair.append(im.convert("RGB").resize((HALF, round(im.height * k)), Image.LANCZOS))
        tiles.append(pair)
    th = tiles[0][0].height
    canvas = Image.new("RGB", (2 * HALF + 6, len(tiles) * (th + 4) + 16), (255, 255, 255))
    d = ImageDraw.Draw(canvas)
    d.text((4, 2), "before", fill=(0, 0, 0))
    d.text((HALF + 10, 2), "after", fill=(0, 0, 0))
    for i, (a, b) in enumerate(tiles):
        y = 16 + i * (th + 4)
        canvas.paste(a, (0, y))
        canvas.paste(b, (HALF + 6, y))
    canvas.save(out, optimize=True)
    print(f"wrote {out} ({len(tiles)} panoramas)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
