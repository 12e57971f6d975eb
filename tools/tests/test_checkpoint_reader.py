# SPDX-License-Identifier: Apache-2.0
"""The restricted checkpoint reader: reads data and tensors, refuses code."""

import argparse
import collections
import os
import pickle
import tempfile
import unittest

import torch

from fredsnet import checkpoint_reader


class _RunsCode:
    def __reduce__(self):
        return (os.getpid, ())


class CheckpointReaderTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.tmp.name, "c.pth")

    def tearDown(self):
        self.tmp.cleanup()

    def test_reads_arguments_and_tensors_like_torch_load(self):
        sd = collections.OrderedDict()
        sd["w"] = torch.randn(3, 2, 1, 1)
        sd["half"] = torch.randn(4).half()
        sd["count"] = torch.tensor(7)
        sd["view"] = torch.arange(12.0).view(3, 4)[:, 1]  # shares storage, strided
        sd["empty"] = torch.empty(0)
        obj = {"args": {"lr": 1e-4, "ns": argparse.Namespace(epochs=30), "flip": True,
                        "sizes": (256, 512), "none": None},
               "kargs": {"num_classes": 14, "backbone": "resnet50"}, "state_dict": sd}
        torch.save(obj, self.path)
        got = checkpoint_reader.load(self.path)
        self.assertEqual(got["args"]["lr"], 1e-4)
        self.assertEqual(got["args"]["ns"].epochs, 30)
        self.assertEqual(got["kargs"], obj["kargs"])
        self.assertEqual(list(got["state_dict"]), list(sd))
        for k, v in sd.items():
            self.assertEqual(got["state_dict"][k].dtype, v.dtype, k)
            self.assertTrue(torch.equal(got["state_dict"][k], v), k)

    def test_refuses_globals_that_run_code(self):
        torch.save({"state_dict": {}, "x": _RunsCode()}, self.path)
        with self.assertRaises(pickle.UnpicklingError) as cm:
            checkpoint_reader.load(self.path)
        self.assertIn("not allowed", str(cm.exception))

    def test_refuses_non_zip(self):
        with open(self.path, "wb") as f:
            pickle.dump({"a": 1}, f)
        with self.assertRaises(pickle.UnpicklingError):
            checkpoint_reader.load(self.path)


if __name__ == "__main__":
    unittest.main()
