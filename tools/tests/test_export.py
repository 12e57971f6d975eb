# SPDX-License-Identifier: Apache-2.0
"""Exported tensors against expectations written from docs/MODEL_FORMAT.md by hand."""

import collections
import json
import os
import tempfile
import unittest

import numpy as np
import torch

from fredsnet import configs, export, safetensors_io
from fredsnet.model import FreDSNet
from tests import helpers  # noqa: F401

# Tensors per block, counted from the doc's lists.
BN = 4
CIRC_BN_PRELU = 2 + BN + 1
CIRC_BN = 2 + BN
WCONV_PRELU = 3 * CIRC_BN_PRELU
WCONV_RELU = 3 * CIRC_BN
SPECTRA = 2 + BN + 1 + 2 + BN + 1 + 2
FOURIER_BLOCK = 3 * 2 + SPECTRA + 2 * (BN + 1)
BLOCKS = {"resnet18": [2, 2, 2, 2], "resnet34": [3, 4, 6, 3], "resnet50": [3, 4, 6, 3]}


def expected_count(cfg) -> int:
    per_block = 3 * (1 + BN) if cfg.backbone == "resnet50" else 2 * (1 + BN)
    e = 4 if cfg.backbone == "resnet50" else 1
    backbone = 1 + BN + per_block * sum(BLOCKS[cfg.backbone])
    cin = cfg.stem_width
    for i, p in enumerate(cfg.stage_planes):
        if i > 0 or cin != p * e:
            backbone += 1 + BN
        cin = p * e
    encoder = 4 * FOURIER_BLOCK + 4 * WCONV_PRELU
    decoder = 6 * WCONV_PRELU + 6 * FOURIER_BLOCK + 4
    semantic = 5 * WCONV_RELU + 4 + CIRC_BN
    depth = 3 * WCONV_PRELU + 2 + 2
    return backbone + encoder + decoder + semantic + depth


class UsedTensorsTest(unittest.TestCase):
    def test_counts_for_every_config(self):
        # Worked by hand for two: tiny18 100 backbone + 212 + 322 + 100 + 67 = 801,
        # published 265 + 212 + 322 + 100 + 67 = 966.
        self.assertEqual(expected_count(configs.get("tiny18")), 801)
        self.assertEqual(expected_count(configs.get("published")), 966)
        for name in configs.NAMES:
            cfg = configs.get(name)
            used = export.used_tensors(FreDSNet(cfg))
            self.assertEqual(len(used), expected_count(cfg), name)
            self.assertEqual(len({n for n, _ in used}), len(used), name + ": duplicates")

    def test_tiny18_by_kind(self):
        used = dict(export.used_tensors(FreDSNet(configs.get("tiny18"))))
        kinds = collections.Counter()
        for n in used:
            for suffix in ("running_var", ".Conv.weight", "prelu.weight", "AF1.weight",
                           "bnaf1.1.weight", "num_batches_tracked"):
                if n.endswith(suffix):
                    kinds[suffix] += 1
            if "alpha" in n:
                kinds["alpha"] += 1
        # 18 WConvs (4 encoder, 6 decoder, 5 + 3 mediators), 10 FourierBlocks.
        self.assertEqual(kinds["running_var"], 20 + 18 * 3 + 10 * 4 + 1)
        self.assertEqual(kinds[".Conv.weight"], 18 * 3 + 2)
        self.assertEqual(kinds["prelu.weight"], (4 + 6 + 3) * 3)
        self.assertEqual(kinds["AF1.weight"], 10)
        self.assertEqual(kinds["bnaf1.1.weight"], 10)
        self.assertEqual(kinds["alpha"], 4 + 4 + 2)
        self.assertEqual(kinds["num_batches_tracked"], 0)

    def test_tiny18_sample_names_and_shapes(self):
        used = dict(export.used_tensors(FreDSNet(configs.get("tiny18"))))
        expect = {
            "feature_extractor.encoder.conv1.weight": (8, 3, 7, 7),
            "feature_extractor.encoder.bn1.running_mean": (8,),
            "feature_extractor.encoder.layer1.1.conv2.weight": (8, 8, 3, 3),
            "feature_extractor.encoder.layer2.0.conv1.weight": (16, 8, 3, 3),
            "feature_extractor.encoder.layer2.0.downsample.0.weight": (16, 8, 1, 1),
            "feature_extractor.encoder.layer4.1.bn2.bias": (64,),
            "Encoder.FB1.block.0.conv_gl.weight": (4, 4, 3, 3),
            "Encoder.FB4.block.0.conv_ll.weight": (32, 32, 3, 3),
            "Encoder.FB4.block.0.conv_gg.inConv.0.weight": (16, 32, 1, 1),
            "Encoder.FB4.block.0.conv_gg.AF1.weight": (16,),
            "Encoder.FB4.block.0.conv_gg.midConv.1.running_var": (16,),
            "Encoder.FB4.block.0.conv_gg.AF2.weight": (16,),
            "Encoder.FB4.block.0.conv_gg.outConv.weight": (32, 16, 1, 1),
            "Encoder.FB4.block.0.bnaf2.0.weight": (32,),
            "Encoder.convB1.layer1.0.Conv.weight": (2, 8, 1, 1),
            "Encoder.convB1.layer1.4.Conv.weight": (16, 2, 1, 1),
            "Encoder.convB4.layer1.0.Conv.weight": (16, 64, 1, 1),
            "Encoder.convB4.layer1.2.Conv.weight": (16, 16, 3, 3),
            "Encoder.convB4.layer1.4.Conv.weight": (32, 16, 1, 1),
            "Encoder.convB4.layer1.4.prelu.weight": (32,),
            "Decoder.convB4.layer1.0.Conv.weight": (8, 32, 1, 1),
            "Decoder.convB4.layer1.4.Conv.weight": (64, 8, 1, 1),
            "Decoder.convB1.layer1.4.Conv.weight": (8, 4, 1, 1),
            "Decoder.alpha1": (1,),
            "Decoder.U1.0.layer1.4.Conv.weight": (16, 2, 1, 1),
            "Decoder.U2.0.layer1.0.Conv.weight": (4, 16, 1, 1),
            "Decoder.U2.2.block.0.bnaf2.1.weight": (4,),
            "SemanticSegmentator.ScaleMediator.0.0.layer1.0.Conv.weight": (8, 32, 1, 1),
            "SemanticSegmentator.ScaleMediator.4.0.layer1.4.bn.bias": (16,),
            "SemanticSegmentator.alphas.4": (1,),
            "SemanticSegmentator.outSemanticConv.Conv.weight": (14, 16, 3, 3),
            "SemanticSegmentator.outSemanticConv.bn.running_var": (14,),
            "DepthEstimator.ScaleMediator.2.0.layer1.0.prelu.weight": (2,),
            "DepthEstimator.alphas.2": (1,),
            "DepthEstimator.outDepthConv.Conv.weight": (1, 16, 3, 3),
            "DepthEstimator.outDepthConv.Conv.bias": (1,),
        }
        for name, shape in expect.items():
            self.assertIn(name, used)
            self.assertEqual(used[name], shape, name)
        for absent in ("SemanticSegmentator.alphas.0", "DepthEstimator.alphas.0",
                       "DepthEstimator.outDepthConv.bn.weight",
                       "DepthEstimator.outDepthConv.prelu.weight",
                       "SemanticSegmentator.outSemanticConv.prelu.weight",
                       "SemanticSegmentator.ScaleMediator.0.0.layer1.0.prelu.weight",
                       "Encoder.FB1.block.0.AF1.weight", "Encoder.FB1.block.0.AF2.weight",
                       "Encoder.FB1.block.0.conv_gg.inConv.2.weight",
                       "Encoder.FB1.block.0.conv_gg.midConv.2.weight",
                       "feature_extractor.encoder.layer1.0.downsample.0.weight",
                       "feature_extractor.encoder.bn1.num_batches_tracked"):
            self.assertNotIn(absent, used)


class ExportFileTest(unittest.TestCase):
    def test_file_holds_used_tensors_config_and_reloads(self):
        cfg = configs.get("tiny50")
        torch.manual_seed(1)
        model = FreDSNet(cfg).eval()
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "m.safetensors")
            n = export.export(model, path)
            arrays, meta = safetensors_io.load(path)
            reloaded = export.load_model(path)
        self.assertEqual(n, expected_count(cfg))
        self.assertEqual(list(arrays), [name for name, _ in export.used_tensors(model)])
        self.assertTrue(all(a.dtype == np.float32 for a in arrays.values()))
        doc = json.loads(meta["panonav"])
        self.assertEqual(doc["format"], "panonav.fredsnet")
        self.assertEqual(doc["version"], 2)
        self.assertEqual(doc["precision"], "fp32")
        self.assertEqual(doc["class_names"], ["class0", "class1", "class2", "class3", "class4"])
        self.assertEqual(doc["stage_planes"], [4, 8, 8, 16])
        sd = model.state_dict()
        np.testing.assert_array_equal(arrays["Decoder.FB2.block.0.conv_gg.AF1.weight"],
                                      sd["Decoder.FB2.block.0.conv_gg.inConv.2.weight"].numpy())
        x = torch.rand(1, 3, 32, 64)
        with torch.no_grad():
            a, b = model(x), reloaded(x)
        self.assertTrue(torch.equal(a[0], b[0]) and torch.equal(a[1], b[1]))

    def test_published_class_names(self):
        doc = json.loads(configs.get("published").to_json())
        self.assertEqual(doc["class_names"][0], "<UNK>")
        self.assertEqual(doc["class_names"][9], "floor")
        self.assertEqual(len(doc["class_names"]), 14)


if __name__ == "__main__":
    unittest.main()
