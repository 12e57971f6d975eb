# SPDX-License-Identifier: Apache-2.0
"""convert_checkpoint.py on synthetic checkpoints in both accepted formats."""

import collections
import hashlib
import json
import os
import tempfile
import unittest

import numpy as np
import torch

from fredsnet import configs, safetensors_io
from fredsnet.model import FreDSNet
from tests import helpers


def authors_checkpoint(model: FreDSNet, num_classes: int, backbone: str = "resnet50"):
    return {"args": {"lr": 1e-4, "batch_size": 4}, "state_dict": model.state_dict(),
            "kargs": {"num_classes": num_classes, "backbone": backbone}}


class ConvertTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def test_authors_format_with_test_widths(self):
        torch.manual_seed(2)
        model = FreDSNet(configs.get("tiny18"))
        torch.save(authors_checkpoint(model, 14, "resnet18"), self.path("a.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("a.pth"), self.path("a.st"),
                             "--config", "tiny18", "--input-size", "128x256")
        self.assertEqual(r.returncode, 0, r.stderr)
        arrays, meta = safetensors_io.load(self.path("a.st"))
        doc = json.loads(meta["panonav"])
        self.assertEqual((doc["input_h"], doc["input_w"]), (128, 256))
        self.assertEqual(doc["backbone"], "resnet18")
        self.assertEqual(len(arrays), 801)
        sd = model.state_dict()
        for name in ("Encoder.FB3.block.0.conv_gg.AF2.weight", "Decoder.alpha3",
                     "feature_extractor.encoder.layer3.0.downsample.1.running_var"):
            np.testing.assert_array_equal(arrays[name], sd[name].numpy())

    def test_renamed_key_fails_naming_it(self):
        model = FreDSNet(configs.get("tiny18"))
        sd = collections.OrderedDict(model.state_dict())
        sd["Decoder.FB2.block.0.conv_lg.wieght"] = sd.pop("Decoder.FB2.block.0.conv_lg.weight")
        ckpt = authors_checkpoint(model, 14, "resnet18")
        ckpt["state_dict"] = sd
        torch.save(ckpt, self.path("bad.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("bad.pth"),
                             self.path("bad.st"), "--config", "tiny18")
        self.assertEqual(r.returncode, 2)
        self.assertIn("missing:    Decoder.FB2.block.0.conv_lg.weight", r.stderr)
        self.assertIn("unexpected: Decoder.FB2.block.0.conv_lg.wieght", r.stderr)
        self.assertFalse(os.path.exists(self.path("bad.st")))

    def test_kargs_class_count_must_match_the_tensors(self):
        model = FreDSNet(configs.get("tiny18"))
        torch.save(authors_checkpoint(model, 13, "resnet18"), self.path("c.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("c.pth"), self.path("c.st"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("kargs num_classes is 13 but the class conv has 14 outputs", r.stderr)

    def test_kargs_backbone_must_match_the_tensors(self):
        model = FreDSNet(configs.get("tiny18"))
        torch.save(authors_checkpoint(model, 14, "resnet50"), self.path("b.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("b.pth"), self.path("b.st"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("kargs backbone is 'resnet50' but the tensors are a resnet18", r.stderr)

    def test_widths_and_classes_read_from_the_tensors(self):
        cfg = configs.get("tiny50")  # 5 classes, bottleneck backbone, odd widths
        torch.manual_seed(5)
        model = FreDSNet(cfg)
        torch.save(authors_checkpoint(model, 5, "resnet50"), self.path("w.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("w.pth"), self.path("w.st"),
                             "--input-size", "32x64")
        self.assertEqual(r.returncode, 0, r.stderr)
        _, meta = safetensors_io.load(self.path("w.st"))
        doc = json.loads(meta["panonav"])
        want = cfg.to_dict()
        for k in ("backbone", "stem_width", "stage_planes", "latent", "decoder_tail",
                  "head_width", "num_classes", "class_names"):
            self.assertEqual(doc[k], want[k], k)

    def test_config_option_refuses_other_widths(self):
        model = FreDSNet(configs.get("tiny18"))
        torch.save(authors_checkpoint(model, 14, "resnet18"), self.path("o.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("o.pth"), self.path("o.st"),
                             "--config", "tiny34")
        self.assertEqual(r.returncode, 2)
        self.assertIn("not the --config architecture: backbone 'resnet18'", r.stderr)

    def test_mixed_data_parallel_names_refused(self):
        model = FreDSNet(configs.get("tiny18"))
        sd = collections.OrderedDict(("module." + k if i % 2 else k, v)
                                     for i, (k, v) in enumerate(model.state_dict().items()))
        torch.save(sd, self.path("m.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("m.pth"), self.path("m.st"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("mixes 'module.'-prefixed names", r.stderr)

    def test_provenance_names_the_source(self):
        model = FreDSNet(configs.get("tiny18"))
        ckpt = authors_checkpoint(model, 14, "resnet18")
        torch.save(ckpt, self.path("FreDSNet_weights.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("FreDSNet_weights.pth"),
                             self.path("p.st"))
        self.assertEqual(r.returncode, 0, r.stderr)
        _, meta = safetensors_io.load(self.path("p.st"))
        prov = json.loads(meta["panonav.provenance"])
        with open(self.path("FreDSNet_weights.pth"), "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()
        self.assertEqual(prov["source"], "FreDSNet_weights.pth (sha256 %s)" % digest)
        self.assertEqual(prov["layout"], "authors")
        self.assertEqual(prov["kargs"], {"num_classes": 14, "backbone": "resnet18"})
        self.assertEqual(prov["training_args"], {"lr": 1e-4, "batch_size": 4})

    def test_panonav_training_checkpoint(self):
        cfg = configs.get("tiny34")
        torch.manual_seed(3)
        model = FreDSNet(cfg)
        torch.save({"panonav_config": cfg.to_dict(), "model": model.state_dict()},
                   self.path("p.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("p.pth"), self.path("p.st"))
        self.assertEqual(r.returncode, 0, r.stderr)
        arrays, meta = safetensors_io.load(self.path("p.st"))
        self.assertEqual(json.loads(meta["panonav"]), cfg.to_dict())
        self.assertEqual(len(arrays), 886)

    def test_unknown_checkpoint_layout(self):
        torch.save({"weights": {}}, self.path("u.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("u.pth"), self.path("u.st"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("unrecognised checkpoint", r.stderr)

    def test_published_widths_authors_checkpoint(self):
        torch.manual_seed(4)
        model = FreDSNet(configs.get("published"))
        sd = model.state_dict()
        self.assertEqual(len(sd), 1178)
        torch.save(authors_checkpoint(model, 14), self.path("pub.pth"))
        r = helpers.run_tool("convert_checkpoint.py", self.path("pub.pth"), self.path("pub.st"))
        self.assertEqual(r.returncode, 0, r.stderr)
        arrays, meta = safetensors_io.load(self.path("pub.st"))
        self.assertEqual(len(arrays), 966)
        doc = json.loads(meta["panonav"])
        self.assertEqual((doc["input_h"], doc["input_w"], doc["num_classes"]), (256, 512, 14))
        n = sum(a.size for a in arrays.values())
        unused = sum(sd[k].numel() for k in sd
                     if k not in arrays and not k.endswith("num_batches_tracked"))
        self.assertLess(unused, 0.001 * n)
        np.testing.assert_array_equal(arrays["Encoder.FB4.block.0.conv_ll.weight"],
                                      sd["Encoder.FB4.block.0.conv_ll.weight"].numpy())


if __name__ == "__main__":
    unittest.main()
