# SPDX-License-Identifier: Apache-2.0
"""fredsnet.qat, the quantisation-aware forward pass, against independent expectations:

- its fake quantisation against qsim's integer quantise/dequantise, ties included;
- its integer convolution, add and PReLU add against qsim and quantize.py;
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

import quantize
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
    def test_q11_taps_against_the_float_fractions(self):
        for n_in, n_out, align, factor in ((8, 128, True, 0), (16, 256, True, 0),
                                           (64, 128, True, 0), (4, 64, True, 0),
                                           (16, 32, False, 2.0), (32, 16, False, 0.5)):
            taps = qat.resize_taps(n_in, n_out, align, factor)
            i0, i1, w0, w1 = taps
            np.testing.assert_array_equal((w0 + w1).numpy(), qat.RESIZE_ONE)
            # The float resize of each unit vector gives the float fractions.
            f = np.stack([F.interpolate(torch.eye(n_in)[j].view(1, 1, n_in, 1), size=(n_out, 1),
                                        mode="bilinear", align_corners=align)[0, 0, :, 0].numpy()
                          for j in range(n_in)], 1)
            q = np.zeros((n_out, n_in))
            q[np.arange(n_out), i0.numpy()] += w0.numpy() / qat.RESIZE_ONE
            q[np.arange(n_out), i1.numpy()] += w1.numpy() / qat.RESIZE_ONE
            self.assertLessEqual(np.abs(q - f).max(), 0.5 / qat.RESIZE_ONE + 1e-6)
            if align:
                self.assertGreater(np.abs(q - f).max(), 1e-7)  # the rounding is really applied
            else:
                self.assertLess(np.abs(q - f).max(), 1e-7)  # 1/4, 3/4, 1/2 are exact
            y = qat.two_tap(torch.randn(2, 3, n_in, 5), taps, -2, 1.0 / qat.RESIZE_ONE)
            self.assertEqual(tuple(y.shape), (2, 3, n_out, 5))


class TinyConv(torch.nn.Module):
    """conv + BN + PReLU under the names a calibration document would give them."""

    def __init__(self, seed):
        super().__init__()
        g = torch.Generator().manual_seed(seed)
        self.c = torch.nn.Conv2d(3, 5, 3, padding=1)
        self.bn = torch.nn.BatchNorm2d(5)
        self.p = torch.nn.PReLU(5)
        with torch.no_grad():
            self.c.weight.copy_(torch.randn(5, 3, 3, 3, generator=g))
            self.c.bias.copy_(torch.randn(5, generator=g))
            self.bn.weight.copy_(torch.rand(5, generator=g) + 0.5)
            self.bn.bias.copy_(torch.randn(5, generator=g))
            self.bn.running_mean.copy_(torch.randn(5, generator=g))
            self.bn.running_var.copy_(torch.rand(5, generator=g) + 0.2)
            self.p.weight.copy_(torch.tensor([0.25, -0.5, 0.0, 1.5, 0.1]))


CONV = [{"store": "c", "bias": "c.bias", "bn": "bn", "bn_scale_only": False, "input": "in",
         "group": "", "output": "out", "prelu": "p.weight"}]


class IntegerOpsTest(unittest.TestCase):
    """The integer operators against qsim (and quantize.py for the weights)."""

    def test_conv_matches_qsim(self):
        for seed in range(3):
            model = TinyConv(seed)
            s_in, z_in = qsim.activation_params(-1.5, 2.0)
            s_out, z_out = qsim.activation_params(-3.0, 9.0)
            net = qat.QatNet(model, {"in": (s_in, z_in), "out": (s_out, z_out)}, CONV)
            r = np.random.default_rng(seed)
            xq = r.integers(-128, 128, size=(7, 9, 3)).astype(np.int8)
            x = torch.from_numpy(qsim.dequantize(xq, s_in, z_in)).permute(2, 0, 1)[None]
            with torch.no_grad():
                got = net.conv("c", x, "out", 3, act="prelu")[0].permute(1, 2, 0).numpy()
            tensors = {k: v.detach().numpy() for k, v in model.state_dict().items()}
            ranges = {"activations": {"in": {"min": float(s_in * (-128 - z_in)),
                                              "max": float(s_in * (127 - z_in))},
                                       "out": {"min": -3.0, "max": 9.0}}, "convs": CONV}
            meta = {"panonav": json.dumps({"precision": "fp32"})}
            q, m = quantize.quantize(tensors, meta, ranges, "minmax")
            acts = json.loads(m["panonav"])["quantisation"]["activations"]
            self.assertEqual((np.float32(acts["out"]["scale"]), acts["out"]["zero_point"]),
                             (np.float32(s_out), z_out))
            w = q["c.qweight"].transpose(0, 2, 3, 1)
            rq = qsim.conv_requant_params(s_in, q["c.wscale"], s_out, tensors["p.weight"])
            want = qsim.conv2d(xq, w, q["c.bias_q"], z_in, rq, z_out, pad=1,
                               activation="prelu")
            np.testing.assert_array_equal(got, qsim.dequantize(want, s_out, z_out))

    def test_integer_conv2d_is_exact(self):
        r = np.random.default_rng(9)
        for cin, k in ((3, 3), (64, 3), (128, 3), (512, 1)):  # direct, and split at 576+ taps
            x = r.integers(-255, 256, size=(1, cin, 6, 7))
            w = r.integers(-127, 128, size=(4, cin, k, k))
            x[..., 0, 0] = 255  # the worst case at one output: every product at its maximum
            w[0] = 127
            got = qat.integer_conv2d(torch.from_numpy(x), torch.from_numpy(w).float(), 1, k // 2)
            want = qsim.conv2d_acc(x[0].transpose(1, 2, 0), w.transpose(0, 2, 3, 1), None, 0,
                                   pad=k // 2)
            np.testing.assert_array_equal(got[0].permute(1, 2, 0).numpy(), want)

    def test_add_and_prelu_add_match_qsim_on_ties(self):
        net = qat.QatNet(TinyConv(0), {"in": (1.0, 0), "out": (1.0, 0)}, CONV)
        r = np.random.default_rng(5)
        # s_a / s_out = 1/2 exactly: every odd (a - za) lands on a tie.
        net.acts.update({"a": (0.5, -3), "b": (0.37, 11), "o": (1.0, 2)})
        qa = r.integers(-128, 128, size=(1, 5, 6, 7))
        qb = r.integers(-128, 128, size=(1, 5, 6, 7))
        a = torch.from_numpy(qsim.dequantize(qa, 0.5, -3))
        b = torch.from_numpy(qsim.dequantize(qb, 0.37, 11))
        for alpha in (1.0, -0.75):
            with torch.no_grad():
                got = net.add(a, "a", b, "b", alpha, "o").numpy()
            ma, mb, sh = qsim.add_multipliers(0.5, np.float64(np.float32(alpha)) * np.float64(
                np.float32(0.37)))
            want = qsim.add(qa, qb, -3, 11, ma, mb, sh, 2)
            np.testing.assert_array_equal(got, qsim.dequantize(want, 1.0, 2))
        slopes = torch.tensor([0.25, -0.5, 0.0, 1.5, 0.1])
        with torch.no_grad():
            got = net.prelu_add(a, "a", slopes, b, "b", "o").numpy()
        # One rounding of PReLU(a) + b: the exact real value, rounded half away from zero.
        real = (np.where(qa + 3 < 0, slopes.numpy().reshape(1, -1, 1, 1).astype(np.float64), 1.0)
                * (qa + 3) * 0.5 + (qb - 11) * np.float64(np.float32(0.37)))
        want = np.clip(qsim.round_half_away(real) + 2, -128, 127) - 2
        diff = np.abs(got - want)
        # Multipliers are 31-bit: only values within 2^-30 of a tie may round differently.
        near = np.abs(np.abs(real - np.floor(real)) - 0.5) < 1e-6
        self.assertTrue(np.all(diff[~near] == 0))
        self.assertTrue(np.any(near & (qa + 3 >= 0)))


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

        # The integer simulation: the engine's labels, its depth to float32 rounding (the
        # float island and the fp32 depth head are float in both, in different orders).
        labels_equal, depth_rel = agreement()
        self.assertEqual(labels_equal, 1.0)
        self.assertLess(depth_rel, 1e-5)
        # Convolutions requantised in float32: on this frame one value lands on the other side
        # of a rounding boundary and the difference spreads (measured 0.46 % in depth).
        net.exact = False
        labels_fl, depth_rel_fl = agreement()
        self.assertGreater(depth_rel_fl, 1e-3)
        self.assertGreater(labels_fl, 0.995)
        # Without quantisation the graph is further still: the check sees the quantisation.
        net.enabled = False
        labels_fp, depth_rel_fp = agreement()
        self.assertLess(labels_fp, labels_fl)
        self.assertGreater(depth_rel_fp, depth_rel_fl)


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
