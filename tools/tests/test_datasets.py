# SPDX-License-Identifier: Apache-2.0
"""The real-dataset loaders on tiny fixtures written here in each dataset's published layout.

Each fixture is 64 x 128 and loads at 32 x 64, so nearest-neighbour resizing keeps source
pixel (2 i + 1, 2 j + 1) for output pixel (i, j); the expected depths and classes below are
worked out by hand from the values written.
"""

import json
import os
import shutil
import struct
import tempfile
import unittest
import zlib

import numpy as np
from PIL import Image

from tests import helpers  # noqa: F401
from fredsnet.datasets import DataError, exr, open_source, parse_spec
from fredsnet.datasets.cache import CachedSource
from fredsnet.datasets.common import centre_indices, resize_nearest

H, W = 64, 128
SIZE = (32, 64)


def _rgb(seed=0):
    rng = np.random.default_rng(seed)
    return rng.integers(0, 256, (H, W, 3), dtype=np.uint8)


def _save16(path, a):
    Image.fromarray(a.astype(np.uint16)).save(path)


class ResizeTest(unittest.TestCase):
    def test_centre_indices(self):
        self.assertEqual(list(centre_indices(8, 4)), [1, 3, 5, 7])
        self.assertEqual(list(centre_indices(6, 4)), [0, 2, 3, 5])
        self.assertEqual(list(centre_indices(4, 8)), [0, 0, 1, 1, 2, 2, 3, 3])
        a = np.arange(16).reshape(4, 4)
        self.assertEqual(resize_nearest(a, (2, 2)).tolist(), [[5, 7], [13, 15]])


class SpecTest(unittest.TestCase):
    def test_forms(self):
        self.assertEqual(parse_spec("scenes/train"), ("scenegen", "scenes/train", 1.0))
        self.assertEqual(parse_spec("stanford2d3d:/d/s2d3ds:2.5"),
                         ("stanford2d3d", "/d/s2d3ds", 2.5))
        self.assertEqual(parse_spec("structured3d:/d/s3d"), ("structured3d", "/d/s3d", 1.0))
        self.assertEqual(parse_spec("matterport3d60:/d/a:b"), ("matterport3d60", "/d/a:b", 1.0))

    def test_errors(self):
        for bad, why in (("nyu:/d/x", "unknown data kind 'nyu'"),
                         ("scenegen:/d/x:0", "positive number"),
                         ("scenegen:/d/x:-1", "positive number"),
                         ("stanford2d3d:", "no path")):
            with self.assertRaises(DataError) as c:
                parse_spec(bad)
            self.assertIn(why, str(c.exception))


STANFORD_STEM = "camera_0a1b_office_1_frame_equirectangular_domain"


def _write_stanford(root):
    os.makedirs(os.path.join(root, "assets"))
    names = ["<UNK>_0_<UNK>_0", "wall_1_office_1", "chair_3_office_1", "floor_1_office_1",
             "beam_2_hallway_4", "board_1_office_1", "window_2_office_1"]
    with open(os.path.join(root, "assets", "semantic_labels.json"), "w") as f:
        json.dump(names, f)
    for area in ("area_1", "area_5a"):
        pano = os.path.join(root, area, "pano")
        for sub in ("rgb", "depth", "semantic"):
            os.makedirs(os.path.join(pano, sub))
        Image.fromarray(_rgb()).save(os.path.join(pano, "rgb", STANFORD_STEM + "_rgb.png"))
        depth = np.full((H, W), 768, dtype=np.uint16)   # 1.5 m
        depth[1, 1] = 65535                             # no return -> NaN at (0, 0)
        depth[1, 3] = 0                                 # 0 -> NaN at (0, 1)
        depth[3, 5] = 1024 + 256 + 3                    # 2.505859375 m at (1, 2)
        depth[2, 5] = 5000                              # not sampled: row 2 is skipped
        _save16(os.path.join(pano, "depth", STANFORD_STEM + "_depth.png"), depth)
        sem = np.zeros((H, W, 3), dtype=np.uint8)
        sem[:, :] = (0, 0, 1)                           # wall everywhere ...
        sem[5, 7] = (0, 0, 2)                           # chair at (2, 3)
        sem[5, 9] = (0, 0, 3)                           # floor at (2, 4)
        sem[7, 1] = (0, 0, 4)                           # beam at (3, 0)
        sem[7, 3] = (0, 0, 6)                           # window at (3, 1)
        sem[7, 5] = (13, 13, 13)                        # index 855309: past the end -> 0
        sem[7, 7] = (0, 0, 7)                           # index 7: one past the end -> 0
        sem[9, 1] = (0, 0, 0)                           # <UNK> -> 0
        sem[9, 3] = (0, 0, 5)                           # board at (4, 1)
        Image.fromarray(sem).save(os.path.join(pano, "semantic", STANFORD_STEM + "_semantic.png"))


class Stanford2D3DTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.root = os.path.join(cls.tmp, "2d3ds")
        cls.stem = STANFORD_STEM
        _write_stanford(cls.root)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_decodes_depth_and_classes(self):
        src = open_source(parse_spec("stanford2d3d:" + self.root), SIZE)
        self.assertEqual(len(src), 2)  # both areas
        s = src.load(0)
        self.assertEqual(s["rgb"].shape, (32, 64, 3))
        self.assertEqual((s["depth"].shape, s["depth"].dtype), ((32, 64), np.float32))
        d = s["depth"]
        self.assertTrue(np.isnan(d[0, 0]) and np.isnan(d[0, 1]))
        self.assertEqual(float(d[1, 2]), 2.505859375)
        self.assertEqual(float(d[5, 5]), 1.5)
        self.assertEqual(int(np.isnan(d).sum()), 2)
        lab = s["labels"]
        self.assertEqual(lab.dtype, np.uint8)
        want = {(2, 3): 5, (2, 4): 9, (3, 0): 1, (3, 1): 13, (3, 2): 0, (3, 3): 0, (4, 0): 0,
                (4, 1): 2, (0, 0): 12, (10, 10): 12}
        for (i, j), c in want.items():
            self.assertEqual(int(lab[i, j]), c, (i, j))
        # The RGB is the 2 x 2 box average.
        rgb = _rgb().astype(np.float64)
        box = rgb[2:4, 4:6].mean(axis=(0, 1))
        self.assertTrue(np.all(np.abs(s["rgb"][1, 2] - box) <= 1.0))

    def test_one_area_and_glob(self):
        src = open_source(parse_spec("stanford2d3d:" + os.path.join(self.root, "area_5a")), SIZE)
        self.assertEqual(len(src), 1)
        src = open_source(parse_spec("stanford2d3d:" + os.path.join(self.root, "area_[1-4]")),
                          SIZE)
        self.assertEqual([os.path.basename(os.path.dirname(os.path.dirname(os.path.dirname(p))))
                          for p, _, _ in src.items], ["area_1"])

    def test_errors_name_the_file(self):
        bad = os.path.join(self.tmp, "bad")
        shutil.copytree(self.root, bad)
        os.remove(os.path.join(bad, "area_1", "pano", "semantic", self.stem + "_semantic.png"))
        with self.assertRaises(DataError) as c:
            open_source(parse_spec("stanford2d3d:" + bad), SIZE)
        self.assertIn(self.stem + "_semantic.png", str(c.exception))
        with open(os.path.join(bad, "assets", "semantic_labels.json"), "w") as f:
            json.dump(["<UNK>_0_<UNK>_0", "lamp_1_office_1"], f)
        with self.assertRaises(DataError) as c:
            open_source(parse_spec("stanford2d3d:" + os.path.join(bad, "area_5a")), SIZE)
        self.assertIn("'lamp'", str(c.exception))
        os.remove(os.path.join(bad, "assets", "semantic_labels.json"))
        with self.assertRaises(DataError) as c:
            open_source(parse_spec("stanford2d3d:" + bad), SIZE)
        self.assertIn("semantic_labels.json", str(c.exception))
        with self.assertRaises(DataError) as c:
            open_source(parse_spec("stanford2d3d:" + os.path.join(self.tmp, "none")), SIZE)
        self.assertIn("no such folder", str(c.exception))


def _rle_encode(b: bytes) -> bytes:
    """OpenEXR's RLE: a count byte c >= 0 repeats the next byte c + 1 times, c < 0 copies -c
    literal bytes (runs of 3 or more are repeated, at most 128 at a time)."""
    out, i, n = bytearray(), 0, len(b)
    while i < n:
        j = i
        while j < n and j - i < 128 and b[j] == b[i]:
            j += 1
        if j - i >= 3:
            out += struct.pack("b", j - i - 1) + b[i:i + 1]
            i = j
            continue
        j = i
        while j < n and j - i < 127 and not (j + 2 < n and b[j] == b[j + 1] == b[j + 2]):
            j += 1
        j = max(j, i + 1)
        out += struct.pack("b", -(j - i)) + b[i:j]
        i = j
    return bytes(out)


def _write_rle_exr(path, plane):
    """One HALF channel 'Y', RLE: built by hand from the layout the reader documents (half
    floats: RLE finds runs in their split high and low bytes)."""
    h, w = plane.shape
    win = struct.pack("<iiii", 0, 0, w - 1, h - 1)

    def attr(name, typ, value):
        return name.encode() + b"\0" + typ.encode() + b"\0" + struct.pack("<i", len(value)) + value

    header = struct.pack("<iI", exr.MAGIC, 2)
    header += attr("channels", "chlist", b"Y\0" + struct.pack("<iB3xii", 1, 0, 1, 1) + b"\0")
    header += attr("compression", "compression", b"\x01")
    header += attr("dataWindow", "box2i", win) + attr("displayWindow", "box2i", win)
    header += attr("lineOrder", "lineOrder", b"\0") + b"\0"
    chunks = []
    for y in range(h):
        raw = np.frombuffer(plane[y].astype("<f2").tobytes(), dtype=np.uint8)
        inter = np.concatenate([raw[0::2], raw[1::2]]).astype(np.int64)
        delta = inter.copy()
        delta[1:] = (inter[1:] - inter[:-1] + 128) & 0xFF
        data = _rle_encode(delta.astype(np.uint8).tobytes())
        if len(data) >= raw.size:
            data = raw.tobytes()
        chunks.append(struct.pack("<ii", y, len(data)) + data)
    at = len(header) + 8 * h
    offsets = []
    for c in chunks:
        offsets.append(at)
        at += len(c)
    with open(path, "wb") as f:
        f.write(header + struct.pack("<%dQ" % h, *offsets) + b"".join(chunks))


class ExrTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        # Depth-like: flat patches (runs for RLE, redundancy for zlib) and some noise.
        rng = np.random.default_rng(1)
        rows, cols = np.mgrid[0:37, 0:21]
        self.plane = (1.0 + 0.25 * (rows // 5) + 0.5 * (cols // 7)).astype(np.float32)
        self.plane[rng.random((37, 21)) < 0.03] = 3.1415927

    def assert_compressed(self, path, comp, itemsize=4):
        # Most blocks are stored compressed, so the decompression path is what is tested
        # (a block that would not shrink is stored raw, which is tested too).
        with open(path, "rb") as f:
            buf = f.read()
        _, pos = exr.read_header(buf)
        lines = 16 if comp == "ZIP" else 1
        n = (37 + lines - 1) // lines
        packed = 0
        for k, off in enumerate(struct.unpack_from("<%dQ" % n, buf, pos)):
            raw = min(lines, 37 - k * lines) * len(self.channels) * 21 * itemsize
            packed += struct.unpack_from("<ii", buf, off)[1] < raw
        self.assertGreater(packed, n // 2, comp)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_round_trips(self):
        self.channels = ["Y"]
        for comp in ("NONE", "ZIPS", "ZIP"):
            p = os.path.join(self.tmp, comp + ".exr")
            exr.write_exr(p, {"Y": self.plane}, comp)
            self.assertTrue(np.array_equal(exr.read_depth(p), self.plane), comp)
            if comp != "NONE":
                self.assert_compressed(p, comp)
        p = os.path.join(self.tmp, "half.exr")
        exr.write_exr(p, {"R": self.plane, "G": self.plane * 0, "B": self.plane * 0}, "ZIP",
                      half=True)
        got = exr.read_exr(p)
        self.assertEqual(sorted(got), ["B", "G", "R"])
        self.assertTrue(np.array_equal(exr.read_depth(p),
                                       self.plane.astype(np.float16).astype(np.float32)))
        p = os.path.join(self.tmp, "rle.exr")
        _write_rle_exr(p, self.plane)
        self.assert_compressed(p, "RLE", 2)
        self.assertTrue(np.array_equal(exr.read_depth(p),
                                       self.plane.astype(np.float16).astype(np.float32)))

    def test_zip_block_layout(self):
        # A ZIP block holds 16 lines, each line all channels in alphabetical order.
        p = os.path.join(self.tmp, "two.exr")
        exr.write_exr(p, {"Z": self.plane, "A": -self.plane}, "ZIP")
        with open(p, "rb") as f:
            buf = f.read()
        _, pos = exr.read_header(buf)
        first = struct.unpack_from("<Q", buf, pos)[0]
        y, size = struct.unpack_from("<ii", buf, first)
        packed = zlib.decompress(buf[first + 8:first + 8 + size])
        self.assertEqual((y, len(packed)), (0, 16 * 2 * 21 * 4))
        got = exr.read_exr(p)
        self.assertTrue(np.array_equal(got["A"], -self.plane))
        self.assertTrue(np.array_equal(exr.read_depth(p), self.plane))

    def test_refusals(self):
        p = os.path.join(self.tmp, "piz.exr")
        exr.write_exr(p, {"Y": self.plane}, "NONE")
        with open(p, "rb") as f:
            buf = bytearray(f.read())
        at = buf.index(b"compression\0compression\0") + len("compression\0compression\0") + 4
        buf[at] = 4  # PIZ
        with open(p, "wb") as f:
            f.write(buf)
        with self.assertRaises(DataError) as c:
            exr.read_depth(p)
        self.assertIn("PIZ is not supported", str(c.exception))
        with open(p, "wb") as f:
            f.write(b"\x89PNG not an exr")
        with self.assertRaises(DataError) as c:
            exr.read_depth(p)
        self.assertIn("not an OpenEXR file", str(c.exception))


def _write_matterport3d60(root):
    mp = os.path.join(root, "Matterport3D")
    os.makedirs(mp)
    for k in range(2):
        stem = os.path.join(mp, "%d_7812e14df5e746388ff6cfe8b043950a1" % k)
        Image.fromarray(_rgb(k)).save(stem + "_color_0_Left_Down_0.0.png")
        depth = np.full((H, W), 2.25, dtype=np.float32)
        depth[1, 1] = np.inf
        depth[1, 3] = 0.0
        depth[1, 5] = np.nan
        depth[1, 7] = -1.0
        depth[1, 9] = 1e6
        depth[3, 3] = 3.125
        exr.write_exr(stem + "_depth_0_Left_Down_0.0.exr", {"Y": depth}, "ZIP")


class Matterport3D60Test(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.root = os.path.join(cls.tmp, "3D60")
        _write_matterport3d60(cls.root)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_depth_only(self):
        for path in (self.root, os.path.join(self.root, "Matterport3D")):
            src = open_source(parse_spec("matterport3d60:" + path), SIZE)
            self.assertEqual(len(src), 2)
            self.assertFalse(src.has_labels)
        s = src.load(1)
        d = s["depth"]
        self.assertTrue(all(np.isnan(d[0, j]) for j in range(5)))
        self.assertEqual(int(np.isnan(d).sum()), 5)
        self.assertEqual(float(d[1, 1]), 3.125)
        self.assertEqual(float(d[10, 10]), 2.25)
        self.assertEqual(int(s["labels"].max()), 0)
        self.assertEqual(s["labels"].shape, (32, 64))

    def test_missing_depth(self):
        bad = os.path.join(self.tmp, "bad")
        shutil.copytree(self.root, bad)
        victim = os.path.join(bad, "Matterport3D",
                              "1_7812e14df5e746388ff6cfe8b043950a1_depth_0_Left_Down_0.0.exr")
        os.remove(victim)
        with self.assertRaises(DataError) as c:
            open_source(parse_spec("matterport3d60:" + bad), SIZE)
        self.assertIn(victim, str(c.exception))


def _write_structured3d(root):
    full = os.path.join(root, "scene_00000", "2D_rendering", "485142", "panorama", "full")
    os.makedirs(full)
    os.makedirs(os.path.join(root, "scene_00000", "2D_rendering", "485142", "panorama",
                             "simple"))  # other configurations are not read
    Image.fromarray(np.dstack([_rgb(), np.full((H, W), 255, np.uint8)])).save(
        os.path.join(full, "rgb_rawlight.png"))  # RGBA, as some renderings are
    depth = np.full((H, W), 1800, dtype=np.uint16)      # 1.8 m
    depth[1, 1] = 0                                     # no reading
    depth[1, 3] = 65535                                 # 65.535 m, valid
    depth[3, 1] = 2345
    _save16(os.path.join(full, "depth.png"), depth)
    sem = np.ones((H, W), dtype=np.uint8)               # wall
    ids = {(5, 1): 2, (5, 3): 22, (5, 5): 5, (5, 7): 11, (5, 9): 13, (5, 11): 20,
           (5, 13): 3, (5, 15): 0, (5, 17): 41, (5, 19): 10, (5, 21): 14, (5, 23): 30,
           (5, 25): 40, (5, 27): 16, (5, 29): 19, (5, 31): 12}
    for (r, c), v in ids.items():
        sem[r, c] = v
    im = Image.fromarray(sem, mode="L").convert("P")
    im.putpalette([(i * 37) % 256 for i in range(768)])  # display colours only
    im.save(os.path.join(full, "semantic.png"))
    return full


class Structured3DTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.root = os.path.join(cls.tmp, "Structured3D")
        cls.full = _write_structured3d(cls.root)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_decodes_depth_and_classes(self):
        for path in (self.root, self.tmp, os.path.join(self.root, "scene_00000")):
            src = open_source(parse_spec("structured3d:" + path), SIZE)
            self.assertEqual(len(src), 1, path)
        s = src.load(0)
        # Millimetres, rounded to the 1/512 m steps every real-dataset sample is given:
        # 2345 mm -> 1201 / 512 m, 65535 mm -> 33554 / 512 m (valid), 1800 mm -> 922 / 512 m.
        d = s["depth"]
        self.assertTrue(np.isnan(d[0, 0]))
        self.assertEqual(float(d[0, 1]), 33554 / 512)
        self.assertEqual(float(d[1, 0]), 1201 / 512)
        self.assertEqual(float(d[7, 7]), 922 / 512)
        self.assertEqual(int(np.isnan(d).sum()), 1)
        # NYU40 id -> class: floor 9, ceiling 4, chair 5, picture -> board 2, blinds ->
        # window 13, floor mat -> floor 9, cabinet -> clutter 6, 0 and 41 unknown,
        # bookshelf -> bookcase 3, desk -> table 11, whiteboard -> board 2, otherprop ->
        # clutter 6, curtain -> window 13, mirror -> board 2, counter -> table 11.
        want = [9, 4, 5, 2, 13, 9, 6, 0, 0, 3, 11, 2, 6, 13, 2, 11]
        self.assertEqual(s["labels"][2, :16].tolist(), want)
        self.assertEqual(int(s["labels"][0, 0]), 12)
        self.assertEqual(s["rgb"].shape, (32, 64, 3))

    def test_colour_semantic_refused(self):
        bad = os.path.join(self.tmp, "bad")
        shutil.copytree(self.root, bad)
        sem = os.path.join(bad, "scene_00000", "2D_rendering", "485142", "panorama", "full",
                           "semantic.png")
        Image.open(sem).convert("RGB").save(sem)
        src = open_source(parse_spec("structured3d:" + bad), SIZE)
        with self.assertRaises(DataError) as c:
            src.load(0)
        self.assertIn("semantic.png: expected an 8-bit index PNG", str(c.exception))


class CacheTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.root = os.path.join(self.tmp, "Structured3D")
        self.full = _write_structured3d(self.root)
        self.cache = os.path.join(self.tmp, "cache")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def open(self):
        return open_source(parse_spec("structured3d:" + self.root), SIZE, cache=self.cache)

    def test_second_read_comes_from_the_cache(self):
        src = self.open()
        self.assertIsInstance(src, CachedSource)
        a = src.load(0)
        # The same sample as without the cache (depth in the 1/512 m encoding both ways).
        plain = open_source(parse_spec("structured3d:" + self.root), SIZE).load(0)
        for k in ("rgb", "depth", "labels"):
            self.assertTrue(np.array_equal(a[k], plain[k], equal_nan=True), k)
        self.assertEqual(float(a["depth"][1, 0]), 1201 / 512)
        self.assertTrue(np.isnan(a["depth"][0, 0]))
        self.assertEqual(int(a["labels"][2, 1]), 4)
        self.assertEqual(int(src.maps()["done"][0]), 1)

        def fail(i):
            raise AssertionError("decoded again")

        src.src.load = fail
        b = src.load(0)
        again = self.open()  # another process would open the same folder
        self.assertEqual(again.dir, src.dir)
        again.src.load = fail
        c = again.load(0)
        for k in ("rgb", "labels"):
            self.assertTrue(np.array_equal(a[k], b[k]) and np.array_equal(a[k], c[k]), k)
        self.assertTrue(np.array_equal(a["depth"], c["depth"], equal_nan=True))
        # A changed file is another cache.
        Image.fromarray(_rgb(5)[:, :, :1].repeat(3, 2)).save(
            os.path.join(self.full, "rgb_rawlight.png"))
        self.assertNotEqual(self.open().dir, src.dir)


if __name__ == "__main__":
    unittest.main()
