# SPDX-License-Identifier: Apache-2.0
"""recompute_bn.py: the running statistics become the plain mean and variance of what each
BatchNorm sees in inference mode, and nothing but the statistics changes."""

import unittest

import numpy as np
import torch

import recompute_bn
from fredsnet import configs
from fredsnet.model import FreDSNet


class _Frames:
    def __init__(self, n, h, w):
        rng = np.random.default_rng(3)
        self.rgb = rng.integers(0, 256, (n, h, w, 3)).astype(np.uint8)

    def __len__(self):
        return len(self.rgb)


class RecomputeBnTest(unittest.TestCase):
    def test_statistics_are_the_mean_over_the_frames(self):
        torch.manual_seed(0)
        cfg = configs.get("tiny18")
        cfg.input_h, cfg.input_w = 32, 64
        model = FreDSNet(cfg)
        frames = _Frames(8, 32, 64)
        bn = recompute_bn.batchnorms(model)[0]
        before = {k: v.clone() for k, v in model.state_dict().items()}
        seen = []
        hook = bn.register_forward_hook(lambda m, i, o: seen.append(i[0].detach().clone()))
        # One batch of all 8 frames: the statistics must be exactly that batch's.
        recompute_bn.recompute(model, frames, batches=1, batch=8)
        hook.remove()
        x = seen[0]
        mean = x.mean(dim=(0, 2, 3))
        var = x.var(dim=(0, 2, 3), unbiased=True)
        torch.testing.assert_close(bn.running_mean, mean, rtol=1e-5, atol=1e-6)
        torch.testing.assert_close(bn.running_var, var, rtol=1e-4, atol=1e-6)
        self.assertFalse(model.training)
        after = model.state_dict()
        for k, v in before.items():
            if "running_" in k or "num_batches" in k:
                continue
            self.assertTrue(torch.equal(v, after[k]), k)


if __name__ == "__main__":
    unittest.main()
