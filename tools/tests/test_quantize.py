# SPDX-License-Identifier: Apache-2.0
"""tools/quantize.py on small hand-made tensor sets and calibration documents: BatchNorm
folding (full and scale-only) checked against the textbook formula, shared scales of a group,
the widening of an output scale whose requantisation factor would reach 1, the range choice,
the int8 layout and metadata of docs/MODEL_FORMAT.md, and --qat-steps refused without
training frames (QAT itself: test_qat.py)."""

import json
import os
import tempfile
import unittest

import numpy as np

import quantize
from fredsnet import qsim, safetensors_io
from tests import helpers


def rng_tensors(seed=0):
    r = np.random.default_rng(seed)
    t = {
        "a.weight": r.normal(size=(4, 3, 3, 3)).astype(np.float32),
        "a.bias": r.normal(size=4).astype(np.float32),
        "bn.weight": r.uniform(0.5, 2, size=4).astype(np.float32),
        "bn.bias": r.normal(size=4).astype(np.float32),
        "bn.running_mean": r.normal(size=4).astype(np.float32),
        "bn.running_var": r.uniform(0.1, 3, size=4).astype(np.float32),
        "g1.weight": r.normal(size=(4, 2, 1, 1)).astype(np.float32),
        "g2.weight": (5 * r.normal(size=(4, 2, 1, 1))).astype(np.float32),
        "p.weight": np.array([0.25, -0.5, 3.0, 0.0], dtype=np.float32),
        "island.weight": r.normal(size=(4, 4, 1, 1)).astype(np.float32),
    }
    return t


def ranges_doc():
    act = lambda lo, hi, mlo, mhi: {"min": lo, "max": hi, "mean_min": mlo, "mean_max": mhi}
    return {
        "frames": 3,
        "activations": {
            "input": act(-2.0, 2.5, -1.5, 2.0),
            "a_out": act(-4.0, 8.0, -1.0, 2.0),
            "g_out": act(0.0, 1e-4, 0.0, 1e-4),  # far too narrow: must be widened
            "DepthEstimator.outDepthConv": act(0.0, 10.0, 0.5, 4.0),
        },
        "convs": [
            {"store": "a", "bias": "a.bias", "bn": "bn", "bn_scale_only": False,
             "input": "input", "group": "", "output": "a_out", "prelu": "p.weight"},
            {"store": "g1", "bias": "", "bn": "", "bn_scale_only": False,
             "input": "a_out", "group": "G", "output": "g_out", "prelu": ""},
            {"store": "g2", "bias": "", "bn": "bn", "bn_scale_only": True,
             "input": "a_out", "group": "G", "output": "g_out", "prelu": ""},
        ],
    }


META = {"panonav": json.dumps({"format": "panonav.fredsnet", "version": 2, "precision": "fp32"})}


class FoldTest(unittest.TestCase):
    def setUp(self):
        self.t = rng_tensors()
        self.out, self.meta = quantize.quantize(self.t, META, ranges_doc(), "minmax")
        self.acts = json.loads(self.meta["panonav"])["quantisation"]["activations"]

    def test_full_fold_reconstructs_textbook_formula(self):
        t = self.t
        k = t["bn.weight"].astype(np.float64) / np.sqrt(t["bn.running_var"] + 1e-5)
        w = t["a.weight"] * k[:, None, None, None]
        b = (t["a.bias"] - t["bn.running_mean"]) * k + t["bn.bias"]
        s_w = self.out["a.wscale"]
        np.testing.assert_allclose(s_w, np.abs(w).reshape(4, -1).max(axis=1) / 127, rtol=1e-6)
        deq = self.out["a.qweight"].astype(np.float64) * s_w[:, None, None, None]
        self.assertLessEqual(np.abs(deq - w).max(), 0.5 * s_w.max() + 1e-7)
        s_in = self.acts["input"]["scale"]
        bias = self.out["a.bias_q"].astype(np.float64) * s_in * s_w
        np.testing.assert_allclose(bias, b, atol=0.5 * s_in * s_w.max() + 1e-7)
        self.assertEqual(self.out["a.qweight"].dtype, np.int8)
        self.assertEqual(self.out["a.bias_q"].dtype, np.int32)
        self.assertLessEqual(np.abs(self.out["a.qweight"].astype(int)).max(), 127)
        self.assertEqual(np.abs(self.out["a.qweight"].astype(int)).max(), 127)

    def test_scale_only_fold_has_no_shift(self):
        t = self.t
        k = t["bn.weight"].astype(np.float64) / np.sqrt(t["bn.running_var"] + 1e-5)
        w = t["g2.weight"] * k[:, None, None, None]
        deq = self.out["g2.qweight"].astype(np.float64) * self.out["g2.wscale"][:, None, None, None]
        np.testing.assert_allclose(deq, w, atol=0.5 * self.out["g2.wscale"].max() + 1e-7)
        np.testing.assert_array_equal(self.out["g2.bias_q"], 0)  # no bias, no BN shift

    def test_group_shares_weight_scales(self):
        np.testing.assert_array_equal(self.out["g1.wscale"], self.out["g2.wscale"])
        t = self.t
        k = t["bn.weight"].astype(np.float64) / np.sqrt(t["bn.running_var"] + 1e-5)
        w2 = (t["g2.weight"] * k[:, None, None, None]).reshape(4, -1)
        both = np.maximum(np.abs(t["g1.weight"]).reshape(4, -1).max(axis=1),
                          np.abs(w2).max(axis=1))
        np.testing.assert_allclose(self.out["g1.wscale"], both / 127, rtol=1e-6)

    def test_requantisation_factors_below_one(self):
        for conv in ranges_doc()["convs"]:
            s_in = np.float64(self.acts[conv["input"]]["scale"])
            s_out = np.float64(self.acts[conv["output"]]["scale"])
            f = s_in * self.out[conv["store"] + ".wscale"].astype(np.float64) / s_out
            if conv["prelu"]:
                f = f * np.maximum(1, np.abs(self.t[conv["prelu"]]))
            self.assertLess(f.max(), 1.0, conv["store"])
            for m in f:  # the C++ rule accepts them
                qsim.conv_multiplier(m)
        # g_out was calibrated to [0, 1e-4] and had to grow.
        self.assertGreater(self.acts["g_out"]["scale"], 1e-4 / 255)

    def test_layout_and_metadata(self):
        for gone in ("a.weight", "a.bias", "bn.weight", "bn.running_var", "g1.weight"):
            self.assertNotIn(gone, self.out)
        np.testing.assert_array_equal(self.out["island.weight"], self.t["island.weight"])
        np.testing.assert_array_equal(self.out["p.weight"], self.t["p.weight"])
        cfg = json.loads(self.meta["panonav"])
        self.assertEqual(cfg["precision"], "int8")
        q = cfg["quantisation"]
        self.assertEqual((q["scheme"], q["version"], q["spectral"]), ("panonav.int8", 1, "float"))
        self.assertEqual(q["depth_head"], "int8")  # quantize()'s default; the CLI's is float
        self.assertEqual(set(q["activations"]), set(ranges_doc()["activations"]))
        for name, a in q["activations"].items():
            self.assertGreater(a["scale"], 0, name)
            self.assertTrue(-128 <= a["zero_point"] <= 127, name)
            self.assertEqual(np.float32(a["scale"]), a["scale"], name)  # float32 exactly
        # ReLU-like range [0, hi]: real 0 is the lowest code.
        self.assertEqual(q["activations"]["DepthEstimator.outDepthConv"]["zero_point"], -128)

    def test_range_modes(self):
        _, meta = quantize.quantize(self.t, META, ranges_doc(), "mean")
        acts = json.loads(meta["panonav"])["quantisation"]["activations"]
        s, z = qsim.activation_params(-1.5, 2.0)
        self.assertEqual(acts["input"]["scale"], float(s))
        self.assertEqual(acts["input"]["zero_point"], z)
        # The network's outputs keep their full range.
        s, z = qsim.activation_params(0.0, 10.0)
        self.assertEqual(acts["DepthEstimator.outDepthConv"]["scale"], float(s))

    def test_refuses_int8_input_and_missing_activations(self):
        bad = {"panonav": json.dumps({"precision": "int8"})}
        with self.assertRaises(ValueError):
            quantize.quantize(self.t, bad, ranges_doc(), "minmax")
        doc = ranges_doc()
        del doc["activations"]["a_out"]
        with self.assertRaises(ValueError):
            quantize.quantize(self.t, META, doc, "minmax")


class CliTest(unittest.TestCase):
    def test_round_trip_through_files_and_qat_needs_frames(self):
        with tempfile.TemporaryDirectory() as d:
            model = os.path.join(d, "m.safetensors")
            ranges = os.path.join(d, "r.json")
            out = os.path.join(d, "q.safetensors")
            safetensors_io.save(model, rng_tensors(), META)
            with open(ranges, "w") as f:
                json.dump(ranges_doc(), f)
            r = helpers.run_tool("quantize.py", model, "--ranges", ranges, "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            tensors, meta = safetensors_io.load(out)
            self.assertEqual(tensors["a.qweight"].dtype, np.int8)
            cfg = json.loads(meta["panonav"])
            self.assertEqual(cfg["precision"], "int8")
            self.assertEqual(cfg["quantisation"]["depth_head"], "float")
            r = helpers.run_tool("quantize.py", model, "--ranges", ranges, "--out", out,
                                 "--qat-steps", "10")
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("needs training frames", r.stderr)


if __name__ == "__main__":
    unittest.main()
