# SPDX-License-Identifier: Apache-2.0
"""The committed parity fixtures agree with the reference model and regenerate."""

import os
import tempfile
import unittest

import numpy as np
import torch

from fredsnet import export
from tests import helpers

NAMES = ("x1", "x2", "x3", "x4", "f1", "f2", "f3", "f4", "z",
         "d1", "d2", "d3", "d4", "d5", "d6")


class FixtureTest(unittest.TestCase):
    def check_fixture(self, name):
        d = os.path.join(helpers.FIXTURES, name)
        model = export.load_model(os.path.join(d, "model.safetensors"))
        cfg = model.cfg
        rgb = np.load(os.path.join(d, "input.npy"))
        self.assertEqual(rgb.shape, (cfg.input_h, cfg.input_w, 3))
        self.assertEqual(rgb.dtype, np.float32)
        self.assertTrue(0.0 <= rgb.min() and rgb.max() <= 1.0)
        x = torch.from_numpy(rgb.transpose(2, 0, 1).copy())[None]
        with torch.no_grad():
            depth, logits, named = model(x, return_intermediates=True)
        want_depth = np.load(os.path.join(d, "depth.npy"))
        want_logits = np.load(os.path.join(d, "logits.npy"))
        labels = np.load(os.path.join(d, "labels.npy"))
        np.testing.assert_allclose(depth[0, 0].numpy(), want_depth, rtol=1e-4, atol=1e-4)
        np.testing.assert_allclose(logits[0].numpy(), want_logits, rtol=1e-4, atol=1e-4)
        self.assertEqual(labels.dtype, np.uint8)
        # First maximal index, found without argmax: the lowest class attaining the max.
        is_max = want_logits == want_logits.max(axis=0, keepdims=True)
        classes = np.arange(cfg.num_classes)[:, None, None]
        first_max = np.where(is_max, classes, cfg.num_classes).min(axis=0)
        np.testing.assert_array_equal(labels, first_max)
        self.assertGreaterEqual(len(np.unique(labels)), min(5, cfg.num_classes))
        self.assertGreater((want_depth > 0).mean(), 0.9)
        inter = os.path.join(d, "intermediates")
        for n in NAMES:
            a = np.load(os.path.join(inter, n + ".npy"))
            ref = named[n][0].permute(1, 2, 0).numpy()
            self.assertEqual(a.shape, ref.shape, n)
            np.testing.assert_allclose(a, ref, rtol=1e-4, atol=1e-4, err_msg=n)

    def test_tiny18(self):
        self.check_fixture("tiny18")

    def test_tiny34(self):
        self.check_fixture("tiny34")

    def test_tiny50(self):
        self.check_fixture("tiny50")

    def test_tiny50_regenerates(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = helpers.run_tool("make_parity_fixture.py", "--config", "tiny50", "--seed", "1",
                                 "--out", tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(tmp, "intermediates")))
            committed = os.path.join(helpers.FIXTURES, "tiny50")
            for f in ("input.npy", "depth.npy", "logits.npy"):
                np.testing.assert_allclose(np.load(os.path.join(tmp, f)),
                                           np.load(os.path.join(committed, f)),
                                           rtol=1e-4, atol=1e-4, err_msg=f)


if __name__ == "__main__":
    unittest.main()
