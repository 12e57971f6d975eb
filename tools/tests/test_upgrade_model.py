# SPDX-License-Identifier: Apache-2.0
"""upgrade_model.py: a version-1 file becomes the version-2 file of the same weights."""

import json
import os
import re
import tempfile
import unittest

import numpy as np
import torch

from fredsnet import configs, export, safetensors_io
from fredsnet.model import FreDSNet
from tests import helpers

_NEW = re.compile(r"^(SemanticSegmentator|DepthEstimator)\.ScaleMediator\.(\d+)\.0\.layer1\.")


def downgrade(src: str, dst: str, activations=None) -> None:
    """Writes src as version 1 wrote it: mediators without '.0.', version 1."""
    arrays, meta = safetensors_io.load(src)
    doc = json.loads(meta["panonav"])
    doc["version"] = 1
    if activations is not None:
        doc["quantisation"] = {"activations": activations}
    old = {_NEW.sub(r"\1.ScaleMediator.\2.layer1.", k): v for k, v in arrays.items()}
    safetensors_io.save(dst, old, dict(meta, panonav=json.dumps(doc)))


class UpgradeTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        torch.manual_seed(7)
        self.current = self.path("current.st")
        export.export(FreDSNet(configs.get("tiny18")).eval(), self.current)

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def test_v1_file_upgrades_to_the_current_one(self):
        downgrade(self.current, self.path("v1.st"))
        r = helpers.run_tool("upgrade_model.py", self.path("v1.st"), self.path("v2.st"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("153 mediator tensors renamed", r.stdout)
        want, want_meta = safetensors_io.load(self.current)
        got, got_meta = safetensors_io.load(self.path("v2.st"))
        self.assertEqual(sorted(got), sorted(want))
        for k in want:
            np.testing.assert_array_equal(got[k], want[k])
        self.assertEqual(json.loads(got_meta["panonav"]), json.loads(want_meta["panonav"]))

    def test_int8_activation_names_are_renamed(self):
        acts = {"input": {"scale": 0.1, "zero_point": 0},
                "SemanticSegmentator.ScaleMediator.3.layer1.2": {"scale": 0.2, "zero_point": 1},
                "DepthEstimator.sum": {"scale": 0.3, "zero_point": -2}}
        downgrade(self.current, self.path("v1.st"), acts)
        r = helpers.run_tool("upgrade_model.py", self.path("v1.st"), self.path("v2.st"))
        self.assertEqual(r.returncode, 0, r.stderr)
        _, meta = safetensors_io.load(self.path("v2.st"))
        got = json.loads(meta["panonav"])["quantisation"]["activations"]
        self.assertEqual(sorted(got), ["DepthEstimator.sum", "SemanticSegmentator.ScaleMediator"
                                       ".3.0.layer1.2", "input"])
        self.assertEqual(got["DepthEstimator.sum"], acts["DepthEstimator.sum"])

    def test_current_file_and_in_place_refused(self):
        r = helpers.run_tool("upgrade_model.py", self.current, self.path("x.st"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("already format version 2", r.stderr)
        downgrade(self.current, self.path("v1.st"))
        r = helpers.run_tool("upgrade_model.py", self.path("v1.st"), self.path("v1.st"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("output is the input file", r.stderr)


if __name__ == "__main__":
    unittest.main()
