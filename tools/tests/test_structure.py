# SPDX-License-Identifier: Apache-2.0
"""The published configuration reproduces the authors' checkpoint layout."""

import unittest

import torch

from fredsnet import configs
from fredsnet.model import FreDSNet
from tests import helpers  # noqa: F401  (thread count)


class PublishedStructureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.model = FreDSNet(configs.get("published"))
        cls.sd = cls.model.state_dict()

    def test_state_dict_has_1178_entries(self):
        self.assertEqual(len(self.sd), 1178)

    def test_115_94_million_unique_parameters(self):
        n = sum(p.numel() for p in self.model.parameters())
        self.assertEqual(round(n / 1e6, 2), 115.94)

    def test_shared_prelus_are_one_tensor_under_two_names(self):
        s = "Encoder.FB2.block.0.conv_gg."
        self.assertIs(self.model.Encoder.FB2.block[0].conv_gg.AF1,
                      self.model.Encoder.FB2.block[0].conv_gg.inConv[2])
        self.assertEqual(self.sd[s + "AF1.weight"].data_ptr(),
                         self.sd[s + "inConv.2.weight"].data_ptr())
        self.assertEqual(self.sd[s + "AF2.weight"].data_ptr(),
                         self.sd[s + "midConv.2.weight"].data_ptr())
        f = "Decoder.FB1.block.0."
        self.assertEqual(self.sd[f + "AF1.weight"].data_ptr(),
                         self.sd[f + "bnaf1.1.weight"].data_ptr())
        self.assertEqual(self.sd[f + "AF2.weight"].data_ptr(),
                         self.sd[f + "bnaf2.1.weight"].data_ptr())

    def test_unused_modules_exist(self):
        for name in ("SemanticSegmentator.alphas.0",
                     "DepthEstimator.outDepthConv.bn.running_var",
                     "DepthEstimator.outDepthConv.prelu.weight",
                     "SemanticSegmentator.ScaleMediator.4.0.layer1.2.prelu.weight",
                     "Encoder.convB1.layer1.0.bn.num_batches_tracked"):
            self.assertIn(name, self.sd)

    def test_published_widths(self):
        expect = {
            "feature_extractor.encoder.conv1.weight": (64, 3, 7, 7),
            "feature_extractor.encoder.layer4.2.conv3.weight": (2048, 512, 1, 1),
            "feature_extractor.encoder.layer1.0.downsample.0.weight": (256, 64, 1, 1),
            "Encoder.FB4.block.0.conv_ll.weight": (1024, 1024, 3, 3),
            "Encoder.FB4.block.0.conv_gg.midConv.0.weight": (512, 512, 1, 1),
            "Encoder.convB4.layer1.4.Conv.weight": (1024, 512, 1, 1),
            "Decoder.U1.0.layer1.4.Conv.weight": (64, 64, 1, 1),
            "Decoder.U2.2.block.0.conv_gg.outConv.weight": (8, 4, 1, 1),
            "SemanticSegmentator.ScaleMediator.0.0.layer1.0.Conv.weight": (256, 1024, 1, 1),
            "SemanticSegmentator.outSemanticConv.Conv.weight": (14, 128, 3, 3),
            "DepthEstimator.ScaleMediator.2.0.layer1.4.Conv.weight": (128, 4, 1, 1),
            "DepthEstimator.outDepthConv.Conv.weight": (1, 128, 3, 3),
        }
        for name, shape in expect.items():
            self.assertEqual(tuple(self.sd[name].shape), shape, name)


if __name__ == "__main__":
    unittest.main()
