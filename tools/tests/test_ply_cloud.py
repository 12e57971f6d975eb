#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""`panonav infer --cloud` read back by a reader that shares no code with the writer.

The PLY is parsed here from its header with numpy (docs/USER_GUIDE.md, "Seeing the room in
3-D"); the points are checked against infer's own depth.npy (ranges from the camera equal the
depth times the depth scale the header names) and colours against semantic.png and the input
image. Run as `python3 test_ply_cloud.py PANONAV` (ctest does), or with unittest/pytest, which
take $PANONAV_CLI or else build/bin/panonav; without a built program it is skipped.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MODEL = os.path.join(ROOT, "models", "demo-lite-int8.safetensors")
IMAGE = os.path.join(ROOT, "data", "scenes", "000000_rgb.png")
# The program ctest names, else the README's build of this checkout.
CLI = os.environ.get("PANONAV_CLI", "")
if not CLI and os.access(os.path.join(ROOT, "build", "bin", "panonav"), os.X_OK):
    CLI = os.path.join(ROOT, "build", "bin", "panonav")

TYPES = {"float": "<f4", "uchar": "u1"}


def read_ply(path):
    """(header dict, structured vertex array) of a binary little-endian PLY."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    lines = data[:end].decode("ascii").splitlines()
    assert lines[0] == "ply", lines[0]
    header = {"format": None, "comments": [], "count": None, "properties": []}
    for line in lines[1:-1]:
        words = line.split()
        if words[0] == "format":
            header["format"] = " ".join(words[1:])
        elif words[0] == "comment":
            header["comments"].append(line[len("comment "):])
        elif words[0] == "element":
            assert words[1] == "vertex" and header["count"] is None, line
            header["count"] = int(words[2])
        elif words[0] == "property":
            header["properties"].append((words[2], words[1]))
        else:
            raise AssertionError("unexpected header line: " + line)
    dtype = np.dtype([(name, TYPES[t]) for name, t in header["properties"]])
    assert len(data) - end == header["count"] * dtype.itemsize, "size disagrees with header"
    vertices = np.frombuffer(data, dtype=dtype, offset=end, count=header["count"])
    return header, vertices


def read_npy(path):
    return np.load(path)


def read_png(path):
    from PIL import Image  # Debian's python3-pil; PNG decoding only

    return np.asarray(Image.open(path))


def scene_value(header, key):
    for c in header["comments"]:
        words = c.split()
        if words and words[0] == "panonav" and key in words:
            return float(words[words.index(key) + 1])
    raise AssertionError("no " + key + " in the header comments")


def run(*args, check=True):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check:
        assert r.returncode == 0, r.stdout + r.stderr
    return r


class PlyCloud(unittest.TestCase):
    def setUp(self):
        if not CLI:
            self.skipTest("set PANONAV_CLI (or pass the program) to run")
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def infer(self, cloud, *extra):
        out = os.path.join(self.dir, "out")
        run("infer", MODEL, IMAGE, "--out", out, "--cloud", cloud, *extra)
        return out

    def test_semantic_cloud_is_the_depth_map_in_the_robot_frame(self):
        cloud = os.path.join(self.dir, "room.ply")
        out = self.infer(cloud, "--cloud-colors", "semantic")
        header, v = read_ply(cloud)
        self.assertEqual(header["format"], "binary_little_endian 1.0")
        self.assertEqual(
            header["properties"],
            [("x", "float"), ("y", "float"), ("z", "float"), ("red", "uchar"),
             ("green", "uchar"), ("blue", "uchar"), ("label", "uchar")])
        depth = read_npy(os.path.join(out, "depth.npy"))
        usable = np.isfinite(depth) & (depth > 0)
        self.assertEqual(header["count"], int(usable.sum()))
        self.assertGreater(header["count"], 0)

        # Points are written in row-major pixel order: pair them with the usable pixels.
        scale = scene_value(header, "depth_scale")
        h = scene_value(header, "mount_height_m")
        self.assertEqual(h, 0.5)  # the default mount: 0.5 m, level, no offset
        self.assertTrue(0.25 <= scale <= 4.0, scale)
        # The scale is the one the sectors use: `panonav sectors` on the same maps reports it.
        r = run("sectors", os.path.join(out, "depth.npy"), os.path.join(out, "labels.png"),
                "--json")
        fitted = json.loads(r.stdout)["diagnostics"]["depth_scale"]
        self.assertAlmostEqual(fitted, scale, delta=1e-5 * scale)
        x, y, z = (v[k].astype(np.float64) for k in ("x", "y", "z"))
        ranges = np.sqrt(x * x + y * y + (z - h) ** 2)
        expected = scale * depth[usable].astype(np.float64)
        np.testing.assert_allclose(ranges, expected, rtol=1e-4)

        # The equirectangular convention (docs/SECTORS.md): row 0 looks up, the centre column
        # forward, azimuth grows to the left.
        hgt, wid = depth.shape
        rows, cols = np.nonzero(usable)
        el = np.pi / 2 - np.pi * (rows + 0.5) / hgt
        az = np.pi * (1 - 2 * (cols + 0.5) / wid)
        np.testing.assert_allclose(z - h, expected * np.sin(el), atol=1e-4 * expected.max())
        np.testing.assert_allclose(x, expected * np.cos(el) * np.cos(az),
                                   atol=1e-4 * expected.max())
        np.testing.assert_allclose(y, expected * np.cos(el) * np.sin(az),
                                   atol=1e-4 * expected.max())

        labels = read_png(os.path.join(out, "labels.png"))
        semantic = read_png(os.path.join(out, "semantic.png"))
        np.testing.assert_array_equal(v["label"], labels[usable])
        rgb = np.stack([v["red"], v["green"], v["blue"]], axis=1)
        np.testing.assert_array_equal(rgb, semantic[usable][:, :3])

    def test_rgb_cloud_has_the_network_inputs_colours(self):
        # With the area filter an exact 2x shrink is the 2x2 mean, which is easy to write here.
        cloud = os.path.join(self.dir, "rgb.ply")
        out = self.infer(cloud, "--resize", "area", "--cloud-colors", "rgb")
        header, v = read_ply(cloud)
        self.assertIn("colors rgb", header["comments"])
        depth = read_npy(os.path.join(out, "depth.npy"))
        usable = np.isfinite(depth) & (depth > 0)
        image = read_png(IMAGE)[:, :, :3].astype(np.float64)
        hgt, wid = depth.shape
        fy, fx = image.shape[0] // hgt, image.shape[1] // wid
        self.assertEqual((fy * hgt, fx * wid), image.shape[:2])
        small = image.reshape(hgt, fy, wid, fx, 3).mean(axis=(1, 3))
        rgb = np.stack([v["red"], v["green"], v["blue"]], axis=1).astype(np.float64)
        diff = np.abs(rgb - small[usable])
        self.assertLessEqual(diff.max(), 2.0)
        self.assertLess(diff.mean(), 0.6)

    def test_a_tilted_mount_from_config_moves_the_points(self):
        conf = os.path.join(self.dir, "mount.conf")
        with open(conf, "w") as f:
            f.write("mount_height = 0.8\nyaw_deg = 90\n")
        cloud = os.path.join(self.dir, "yaw.ply")
        out = self.infer(cloud, "--config", conf)
        header, v = read_ply(cloud)
        self.assertAlmostEqual(scene_value(header, "mount_height_m"), 0.8, places=6)
        depth = read_npy(os.path.join(out, "depth.npy"))
        usable = np.isfinite(depth) & (depth > 0)
        scale = scene_value(header, "depth_scale")
        ranges = np.sqrt(v["x"].astype(np.float64) ** 2 + v["y"].astype(np.float64) ** 2 +
                         (v["z"].astype(np.float64) - 0.8) ** 2)
        np.testing.assert_allclose(ranges, scale * depth[usable], rtol=1e-4)
        # Yawed a quarter turn left, the camera's forward (centre column, horizon) is +y.
        hgt, wid = depth.shape
        rows, cols = np.nonzero(usable)
        ahead = (cols == wid // 2) & (rows == hgt // 2)
        self.assertTrue(ahead.any())
        i = np.flatnonzero(ahead)[0]
        self.assertGreater(v["y"][i], 0.9 * np.hypot(v["x"][i], v["y"][i]))

    def test_bad_cloud_requests_are_named(self):
        out = os.path.join(self.dir, "out")
        r = run("infer", MODEL, IMAGE, "--out", out, "--cloud", os.path.join(self.dir, "a.ply"),
                "--cloud-colors", "depth", check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--cloud-colors", r.stderr)
        # Onto an input: refused before anything is written.
        r = run("infer", MODEL, IMAGE, "--out", out, "--cloud", IMAGE, check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("refusing to overwrite", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "depth.npy")))
        # Onto one of infer's other outputs.
        r = run("infer", MODEL, IMAGE, "--out", out, "--cloud", os.path.join(out, "depth.npy"),
                check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("one of the outputs", r.stderr)
        # Through a symlink: refused too.
        link = os.path.join(self.dir, "link.ply")
        os.symlink(os.path.join(self.dir, "target.ply"), link)
        r = run("infer", MODEL, IMAGE, "--out", out, "--cloud", link, check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("link.ply", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "target.ply")))

    def test_replay_writes_a_cloud_per_frame(self):
        frames = os.path.join(self.dir, "frames")
        os.mkdir(frames)
        os.symlink(IMAGE, os.path.join(frames, "a.png"))
        out = os.path.join(self.dir, "replay")
        run("replay", "--model", MODEL, "--frames", frames, "--out", out, "--cloud",
            "--cloud-colors", "semantic")
        header, v = read_ply(os.path.join(out, "000000_cloud.ply"))
        self.assertEqual(header["count"], len(v))
        self.assertGreater(len(v), 1000)
        self.assertIn("colors semantic", header["comments"])


if __name__ == "__main__":
    if len(sys.argv) > 1:
        CLI = os.path.abspath(sys.argv.pop(1))
        os.environ["PANONAV_CLI"] = CLI
    unittest.main()
