# SPDX-License-Identifier: Apache-2.0
"""fredsnet.qat, the quantisation-aware forward pass, against independent expectations:

- its fake quantisation against qsim's integer quantise/dequantise, ties included;
- its align-corners resize against torch's (float) and the Q11 rule (int8);
- its fake-quantised weights and biases against the int8 file quantize.py wrote for the pinned
  test pair (tests/fixtures/int8), every convolution of the network;
- its whole forward pass against the C++ int8 engine's output on one frame
  (tests/fixtures/qat, tools/make_qat_fixture.py);
- one fine-tuning step: parameters move, BatchNorm statistics do not."""

import json
import os
import unittest

import numpy as np
import torch
import torch.nn.functional as F
from PIL import Image

from fredsnet import export, qat, qsim, safetensors_io
from tests import helpers

INT8_DIR = os.path.join(helpers.REPO, "tests", "fixtures", "int8")
QAT_DIR = os.path.join(helpers.REPO, "tests", "fixtures", "qat")
FP32 = os.path.join(INT8_DIR, "demo-lite-fp32.safetensors")
INT8 = os.path.join(INT8_DIR, "demo-lite-int8.safetensors")


def fixture_net():
    model = export.load_model(FP32)
    tensors, meta = safetensors_io.load(INT8)
    acts = qat.activation_table(json.loads(meta["panonav"])["quantisation"]["activations"])
    with open(os.path.join(QAT_DIR, "convs.json")) as f:
        convs = json.load(f)
    return qat.QatNet(model, acts, convs, "float"), tensors


def fixture_rgb():
    rgb = np.array(Image.open(os.path.join(QAT_DIR, "rgb.png")).convert("RGB"))
    return torch.from_numpy(rgb).permute(2, 0, 1)[None].float() / 255.0


class FakeQuantTest(unittest.TestCase):
    def test_matches_qsim_including_ties(self):
        r = np.random.default_rng(3)
        for lo, hi in ((-1.3, 4.7), (0.0, 2.0), (-8.0, 0.5)):
            s, z = qsim.activation_params(lo, hi)
            x = r.uniform(lo * 1.3, hi * 1.3, 20000).astype(np.float32)
            # Exact ties (k + 1/2 steps): round half away from zero, not to even.
            ties = ((np.arange(-40, 40) + 0.5) * np.float32(s)).astype(np.float32)
            x = np.concatenate([x, ties])
            want = qsim.dequantize(qsim.quantize(x, s, z), s, z)
            got = qat.fake_quant(torch.from_numpy(x), s, z).numpy()
            np.testing.assert_array_equal(got, want)
            relu = qat.fake_quant(torch.from_numpy(x), s, z, relu=True).numpy()
            np.testing.assert_array_equal(relu, np.maximum(want, 0))

    def test_straight_through_inside_the_range(self):
        s, z = qsim.activation_params(-1.0, 1.0)
        x = torch.tensor([-5.0, -0.3, 0.2, 0.9, 5.0], requires_grad=True)
        qat.fake_quant(x, s, z).sum().backward()
        self.assertEqual(x.grad.tolist(), [0.0, 1.0, 1.0, 1.0, 0.0])


class ResizeTest(unittest.TestCase):
    def test_float_matrix_is_torchs_align_corners(self):
        x = torch.randn(1, 2, 8, 16)
        m = qat.QatNet.__new__(qat.QatNet)
        torch.nn.Module.__init__(m)
        m._resize_cache = {}
        got = m.up_aligned(x, 128, 256, q11=False)
        want = F.interpolate(x, size=(128, 256), mode="bilinear", align_corners=True)
        self.assertLess(float((got - want).abs().max()), 1e-5)

    def test_q11_weights(self):
        for n_in, n_out in ((8, 128), (16, 256), (64, 128), (4, 64)):
            f = qat.align_corners_matrix(n_in, n_out, False).numpy().astype(np.float64)
            q = qat.align_corners_matrix(n_in, n_out, True).numpy().astype(np.float64)
            np.testing.assert_allclose(q.sum(1), 1.0, atol=1e-6)
            steps = q * qat.RESIZE_ONE
            np.testing.assert_allclose(steps, np.round(steps), atol=1e-3)
            self.assertLessEqual(np.abs(q - f).max(), 0.5 / qat.RESIZE_ONE + 1e-6)
            self.assertGreater(np.abs(q - f).max(), 0.0)  # the rounding is really applied


class WeightsTest(unittest.TestCase):
    def test_every_conv_matches_the_quantised_file(self):
        net, q = fixture_net()
        acts = net.acts
        checked = 0
        with torch.no_grad():
            for store, c in net.convs.items():
                members = net.groups[c["group"] or store]
                got = dict(zip(members, net.weights(members)))[store]
                sw = q[store + ".wscale"].astype(np.float32)
                want_w = q[store + ".qweight"].astype(np.float32) * sw.reshape(-1, 1, 1, 1)
                np.testing.assert_array_equal(got[0].numpy(), want_w, err_msg=store)
                sb = np.float64(acts[c["input"]][0]) * sw.astype(np.float64)
                want_b = (q[store + ".bias_q"].astype(np.float64) * sb).astype(np.float32)
                np.testing.assert_allclose(got[1].numpy(), want_b, rtol=1e-6, atol=0,
                                           err_msg=store)
                checked += 1
        self.assertEqual(checked, 126)


class EngineTest(unittest.TestCase):
    def test_forward_matches_the_int8_engine(self):
        net, _ = fixture_net()
        want_depth = np.load(os.path.join(QAT_DIR, "engine_depth.npy"))
        want_labels = np.load(os.path.join(QAT_DIR, "engine_labels.npy"))
        x = fixture_rgb()

        def agreement():
            with torch.no_grad():
                d, logits = net(x)
            d = d[0, 0].numpy()
            labels = logits[0].argmax(0).numpy()
            valid = want_depth > 0.1
            rel = float(np.mean(np.abs(d[valid] - want_depth[valid]) / want_depth[valid]))
            return float(np.mean(labels == want_labels)), rel

        labels_equal, depth_rel = agreement()
        # On this frame the engine and the simulation agree to float32 rounding (measured: every
        # label, depth within 1e-6 relative). On others a value within float32 error of a
        # rounding boundary can round the other way in one low-resolution tensor and move every
        # output pixel a little (make_qat_fixture.py: 3 of 8 training frames bit-identical, the
        # rest within 0.6 % in depth, 99.7 % of labels).
        self.assertEqual(labels_equal, 1.0)
        self.assertLess(depth_rel, 1e-4)
        # The same graph without quantisation (fp32) is far from the engine: the check sees it.
        net.enabled = False
        labels_fp, depth_rel_fp = agreement()
        self.assertLess(labels_fp, 0.995)
        self.assertGreater(depth_rel_fp, 0.01)


class FinetuneTest(unittest.TestCase):
    def test_one_step_moves_weights_not_batchnorm_statistics(self):
        net, _ = fixture_net()
        model = net.model
        rgb = (fixture_rgb()[0].permute(1, 2, 0).numpy() * 255).astype(np.uint8)
        depth_units = np.load(os.path.join(QAT_DIR, "engine_depth.npy")) * 512.0

        class OneScene:
            def __init__(self):
                self.rgb = rgb[None]
                self.depth = depth_units[None].astype(np.uint16)
                self.labels = np.load(os.path.join(QAT_DIR, "engine_labels.npy"))[None]

            def __len__(self):
                return 1

            def class_frequencies(self, n):
                c = np.bincount(self.labels.reshape(-1), minlength=n)[:n].astype(np.float64)
                return c / c.sum()

        w_name = "Encoder.FB1.block.0.conv_ll.weight"
        bn_name = "Encoder.FB1.block.0.bnaf1.0.running_mean"
        before = {k: v.detach().clone() for k, v in model.state_dict().items()}
        scores = []

        def select(step):
            scores.append(step)
            return -step  # the last step always wins here

        best, _, rows = qat.finetune(net, OneScene(), 1, lr=1e-3, batch=1, warmup=1,
                                     select=select, select_every=1, log=lambda s: None)
        after = model.state_dict()
        self.assertEqual(best, 1)
        self.assertEqual(scores, [0, 1])
        self.assertTrue(np.isfinite(rows[0]["total"]))
        self.assertFalse(torch.equal(before[w_name], after[w_name]))
        self.assertTrue(torch.equal(before[bn_name], after[bn_name]))


if __name__ == "__main__":
    unittest.main()
