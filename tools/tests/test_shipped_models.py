# SPDX-License-Identifier: Apache-2.0
"""The shipped models say where they came from (docs/MODEL_FORMAT.md, "Provenance")."""

import hashlib
import json
import os
import unittest

from fredsnet import safetensors_io
from fredsnet.export import PROVENANCE_KEY
from tests import helpers

MODELS = os.path.join(helpers.REPO, "models")


def provenance(name):
    _, meta = safetensors_io.load(os.path.join(MODELS, name))
    return json.loads(meta[PROVENANCE_KEY])


class ShippedModelsTest(unittest.TestCase):
    def test_every_shipped_model_has_the_model_cards_facts(self):
        names = sorted(n for n in os.listdir(MODELS) if n.endswith(".safetensors"))
        self.assertGreaterEqual(len(names), 2)
        for name in names:
            doc = provenance(name)
            for key in ("source", "data", "recipe", "figures", "card"):
                self.assertIn(key, doc, "%s lacks provenance %r" % (name, key))
            self.assertTrue(os.path.exists(os.path.join(helpers.REPO, doc["card"])), name)

    def test_int8_parent_is_the_shipped_fp32_file(self):
        for name in ("demo-lite", "room-lite"):
            with open(os.path.join(MODELS, name + ".safetensors"), "rb") as f:
                digest = hashlib.sha256(f.read()).hexdigest()
            self.assertIn("sha256 %s" % digest, provenance(name + "-int8.safetensors")["parent"],
                          name)


if __name__ == "__main__":
    unittest.main()
