# SPDX-License-Identifier: Apache-2.0
"""train.py's data side: mixing sources by weight, per-source validation, loader workers,
data errors, and the device/AMP options on a machine without a GPU."""

import json
import os
import shutil
import tempfile
import unittest

import numpy as np
import torch
from PIL import Image

from tests import helpers
from tests.test_datasets import (_write_matterport3d60, _write_stanford, _write_structured3d,
                                 H, W)
from tests.test_train import _write_scenes
from fredsnet.datasets.common import Source
from fredsnet.datasets.pipeline import Mixture, StepBatches, TrainSet


class _Constant(Source):
    kind = "test"

    def __init__(self, n, value):
        super().__init__("/nowhere", (32, 64))
        self.items = list(range(n))
        self.value = value

    def load(self, i):
        return {"rgb": np.full((32, 64, 3), self.value, np.uint8),
                "depth": np.full((32, 64), 1.0 + i, np.float32),
                "labels": np.full((32, 64), self.value % 14, np.uint8)}


class MixingTest(unittest.TestCase):
    def setUp(self):
        self.mix = Mixture([_Constant(5, 1), _Constant(50, 2)], [3.0, 1.0])

    def draws(self, seed, steps=500, batch=4):
        ts = TrainSet(self.mix, seed, 0.2, 64)
        return [ts.plan(s, j)[:2] for s in range(steps) for j in range(batch)]

    def test_ratio_follows_the_weights(self):
        d = self.draws(1)
        frac = sum(1 for s, _ in d if s == 0) / len(d)
        # 2000 draws with p = 0.75: standard deviation 0.0097; 4 of them allowed.
        self.assertAlmostEqual(frac, 0.75, delta=0.04)
        self.assertEqual({i for s, i in d if s == 0}, set(range(5)))
        self.assertGreater(len({i for s, i in d if s == 1}), 40)  # uniform within a source

    def test_deterministic_by_seed(self):
        self.assertEqual(self.draws(1, 50), self.draws(1, 50))
        self.assertNotEqual(self.draws(1, 50), self.draws(2, 50))
        ts = TrainSet(self.mix, 7, 0.2, 64)
        a, b = ts[(3, 1)], ts[(3, 1)]
        for k in ("rgb", "depth", "labels"):
            self.assertTrue(torch.equal(a[k], b[k]), k)

    def test_processes_split_the_global_batch(self):
        one = list(StepBatches(4, 7, 8))
        parts = [list(StepBatches(4, 7, 8, rank=r, world=4)) for r in range(4)]
        for k, step in enumerate(one):
            self.assertEqual(step, sum((p[k] for p in parts), []))
        self.assertEqual(one[0][0], (4, 0))
        self.assertEqual(len(one), 3)
        with self.assertRaises(ValueError):
            StepBatches(0, 1, 6, rank=0, world=4)


class FreezeUnusedTest(unittest.TestCase):
    def test_frozen_are_exactly_those_without_gradient(self):
        # DistributedDataParallel needs every trainable parameter to get a gradient.
        import train
        from fredsnet import configs
        from fredsnet.model import FreDSNet
        cfg = configs.get("tiny18")
        m = FreDSNet(cfg)
        self.assertGreater(train.freeze_unused(m), 0)
        d, logits = m(torch.rand(1, 3, cfg.input_h, cfg.input_w))
        (d.sum() + logits.sum()).backward()
        for name, p in m.named_parameters():
            self.assertEqual(p.requires_grad, p.grad is not None, name)


def _train(*args):
    r = helpers.run_tool("train.py", "--threads", "1", "--device", "cpu", *args)
    if r.returncode != 0:
        raise AssertionError(r.stdout + r.stderr)
    return r.stdout


class TrainDataTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.scenes = os.path.join(cls.tmp, "scenes")
        os.makedirs(cls.scenes)
        _write_scenes(cls.scenes, 4)  # 32 x 64, the training size
        cls.s2d3d = os.path.join(cls.tmp, "2d3ds")
        _write_stanford(cls.s2d3d)
        cls.m3d = os.path.join(cls.tmp, "3D60")
        _write_matterport3d60(cls.m3d)
        cls.s3d = os.path.join(cls.tmp, "Structured3D")
        _write_structured3d(cls.s3d)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def common(self, out, *more, workers=0):
        return ["--config", "tiny18", "--out", out, "--steps", "2", "--warmup", "1",
                "--batch", "4", "--log-every", "1", "--workers", str(workers)] + list(more)

    def test_all_four_kinds_mixed_with_validation_per_source(self):
        run = os.path.join(self.tmp, "mixed")
        out = _train(*self.common(
            run, "--data", "scenegen:%s:2" % self.scenes,
            "--data", "stanford2d3d:%s" % self.s2d3d,
            "--data", "matterport3d60:%s:0.5" % self.m3d,
            "--data", "structured3d:%s:0.5" % self.s3d,
            "--val", self.scenes, "--val", "stanford2d3d:%s/area_5a" % self.s2d3d,
            "--val", "matterport3d60:%s" % self.m3d, "--val-every", "2",
            "--cache", os.path.join(self.tmp, "cache")))
        self.assertIn("(50 % of samples)", out)
        self.assertIn("depth only (no labels)", out)
        self.assertIn("stopped at step 2 of 2", out)
        with open(os.path.join(run, "val.jsonl")) as f:
            rows = [json.loads(line) for line in f]
        self.assertEqual([r["source"] for r in rows],
                         ["scenegen:" + self.scenes, "stanford2d3d:%s/area_5a" % self.s2d3d,
                          "matterport3d60:" + self.m3d])
        self.assertEqual([r["frames"] for r in rows], [4, 1, 2])
        self.assertIsNone(rows[2]["miou"])  # no labels, no semantic metrics
        self.assertIsNotNone(rows[2]["delta1"])
        with open(os.path.join(run, "log.csv")) as f:
            totals = [float(line.split(",")[3]) for line in f.read().split("\n")[1:] if line]
        self.assertTrue(all(np.isfinite(totals)) and len(totals) == 2)
        ck = torch.load(os.path.join(run, "last.pt"))
        self.assertEqual(len(ck["class_freq"]), 14)
        self.assertGreater(ck["class_freq"][12], 0)  # wall, from scenegen and the real sets

    def test_depth_only_source_trains(self):
        run = os.path.join(self.tmp, "depth_only")
        _train(*self.common(run, "--data", "matterport3d60:" + self.m3d, "--size", "32", "64"))
        with open(os.path.join(run, "log.csv")) as f:
            rows = [line.split(",") for line in f.read().split("\n")[1:] if line]
        self.assertEqual([float(r[4]) for r in rows], [0.0, 0.0])  # seg: nothing labelled
        self.assertTrue(all(np.isfinite(float(r[3])) for r in rows))

    def test_workers_give_the_same_run(self):
        runs = []
        for n in ("0", "2"):
            run = os.path.join(self.tmp, "workers" + n)
            _train(*self.common(run, "--data", self.scenes, "--data",
                                "stanford2d3d:%s:1" % self.s2d3d, workers=n))
            runs.append(torch.load(os.path.join(run, "last.pt"))["model"])
        for k in runs[0]:
            self.assertTrue(torch.equal(runs[0][k], runs[1][k]), k)

    def test_data_errors_exit_with_one_line(self):
        bad = os.path.join(self.tmp, "bad2d3ds")
        shutil.copytree(self.s2d3d, bad)
        os.remove(os.path.join(bad, "assets", "semantic_labels.json"))
        r = helpers.run_tool("train.py", *self.common(os.path.join(self.tmp, "e1"), "--data",
                                                      "stanford2d3d:" + bad))
        self.assertEqual(r.returncode, 1)
        self.assertIn("train.py: data error: %s: no semantic_labels.json" % bad, r.stderr)
        # A broken file found by a loader worker in the middle of the run.
        s3d = os.path.join(self.tmp, "bad_s3d")
        _write_structured3d(s3d)
        room2 = os.path.join(s3d, "scene_00001")
        shutil.copytree(os.path.join(s3d, "scene_00000"), room2)
        depth = os.path.join(room2, "2D_rendering", "485142", "panorama", "full", "depth.png")
        Image.fromarray(np.zeros((H, W), np.uint8)).save(depth)
        r = helpers.run_tool("train.py", *self.common(os.path.join(self.tmp, "e2"), "--data",
                                                      "structured3d:" + s3d, workers=1))
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("train.py: data error: %s: expected a 16-bit grey PNG, got mode L\n"
                      % depth, r.stderr)

    def test_amp_on_cpu_and_refusals(self):
        run = os.path.join(self.tmp, "amp")
        out = _train(*self.common(run, "--data", self.scenes, "--amp"))
        self.assertIn("AMP bfloat16", out)
        ck = torch.load(os.path.join(run, "last.pt"))
        self.assertTrue(ck["args"]["amp"])
        self.assertTrue(all(torch.isfinite(v).all() for v in ck["model"].values()
                            if v.is_floating_point()))
        _train("--resume", "--out", run, "--steps", "3")  # resumes with AMP as the run had it
        self.assertEqual(torch.load(os.path.join(run, "last.pt"))["step"], 3)
        cases = [(["--amp", "--amp-dtype", "fp16"], "--amp-dtype fp16 needs CUDA"),
                 (["--accum", "3"], "--batch 4 does not split into 1 processes x 3"),
                 (["--sync-bn"], "--sync-bn needs CUDA and several processes")]
        if not torch.cuda.is_available():
            cases.append((["--device", "cuda"], "--device cuda: torch"))
        for extra, msg in cases:
            r = helpers.run_tool("train.py", *self.common(os.path.join(self.tmp, "x"), "--data",
                                                          self.scenes, "--device", "cpu", *extra))
            self.assertEqual(r.returncode, 2, (extra, r.stderr))
            self.assertIn(msg, r.stderr)


if __name__ == "__main__":
    unittest.main()
