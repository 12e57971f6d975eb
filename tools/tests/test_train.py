# SPDX-License-Identifier: Apache-2.0
"""train.py end to end on a few tiny scenes: it learns, resumes exactly, and exports."""

import os
import shutil
import tempfile
import unittest

import numpy as np
import torch
from PIL import Image

from tests import helpers
from fredsnet import export, scenes


def _write_scenes(folder, count, h=32, w=64):
    rng = np.random.default_rng(4)
    for i in range(count):
        rows = np.arange(h)[:, None].repeat(w, 1)
        labels = np.where(rows < h // 3, 4, np.where(rows < 2 * h // 3, 12, 9)).astype(np.uint8)
        depth_m = 1.0 + 2.0 * np.abs(rows - h / 2) / h + 0.5 * (i % 3)
        depth = np.round(depth_m * 512).astype(np.uint16)
        depth[0, :3] = scenes.DEPTH_INVALID
        rgb = np.stack([labels * 18, 255 - labels * 15, rng.integers(0, 60, (h, w))], -1)
        base = os.path.join(folder, "%06d" % i)
        Image.fromarray(rgb.astype(np.uint8)).save(base + "_rgb.png")
        Image.fromarray(depth).save(base + "_depth.png")
        Image.fromarray(labels).save(base + "_labels.png")


def _train(*args):
    r = helpers.run_tool("train.py", "--threads", "1", *args)
    if r.returncode != 0:
        raise AssertionError(r.stdout + r.stderr)
    return r.stdout


class TrainTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.data = os.path.join(cls.tmp, "scenes")
        os.makedirs(cls.data)
        _write_scenes(cls.data, 6)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_reads_scenegen_encoding(self):
        s = scenes.SceneSet(self.data, use_cache=False)
        self.assertEqual((len(s), s.size), (6, (32, 64)))
        m = scenes.depth_metres(s.depth[1])
        self.assertTrue(np.isnan(m[0, 0]))
        self.assertAlmostEqual(float(m[16, 5]), 1.5, places=2)

    def test_resume_is_exact_and_export_loads(self):
        common = ["--config", "tiny18", "--data", self.data, "--batch", "2", "--steps", "6",
                  "--warmup", "2", "--log-every", "1", "--ckpt-every", "100"]
        straight = os.path.join(self.tmp, "straight")
        out = _train(*common, "--out", straight)
        self.assertIn("stopped at step 6 of 6", out)
        # The same run, interrupted after 3 steps by its time limit and resumed.
        split = os.path.join(self.tmp, "split")
        _train(*common, "--out", split, "--steps", "6", "--max-minutes", "1e-9")
        first = torch.load(os.path.join(split, "last.pt"))
        self.assertEqual(first["step"], 1)
        model_file = os.path.join(self.tmp, "m.safetensors")
        _train("--resume", "--out", split, "--export", model_file, "--export-size", "64", "128")
        a = torch.load(os.path.join(straight, "last.pt"))["model"]
        b = torch.load(os.path.join(split, "last.pt"))["model"]
        for k in a:
            self.assertTrue(torch.equal(a[k], b[k]), k)
        cfg = export.read_config(model_file)
        self.assertEqual((cfg.input_h, cfg.input_w), (64, 128))
        export.load_model(model_file)
        # A training checkpoint also converts with the checkpoint tool.
        converted = os.path.join(self.tmp, "converted.safetensors")
        r = helpers.run_tool("convert_checkpoint.py", os.path.join(split, "last.pt"), converted)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(export.read_config(converted).stage_planes, cfg.stage_planes)
        with open(os.path.join(straight, "log.csv")) as f:
            rows = f.read().strip().split("\n")
        self.assertEqual(len(rows), 7)

    def test_loss_falls(self):
        run = os.path.join(self.tmp, "learn")
        _train("--config", "tiny18", "--data", self.data, "--out", run, "--batch", "4",
               "--steps", "40", "--warmup", "5", "--lr", "5e-3", "--log-every", "10",
               "--colour", "0")
        with open(os.path.join(run, "log.csv")) as f:
            totals = [float(r.split(",")[3]) for r in f.read().strip().split("\n")[1:]]
        self.assertLess(totals[-1], 0.7 * totals[0])

    def test_refuses_missing_data(self):
        r = helpers.run_tool("train.py", "--config", "tiny18", "--data", self.tmp + "/none",
                             "--out", os.path.join(self.tmp, "x"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no scenegen scenes", r.stderr)


if __name__ == "__main__":
    unittest.main()
