# SPDX-License-Identifier: Apache-2.0
"""train.py under torchrun (two CPU processes, gloo) takes the same steps as one process.

Why the two runs agree: both train on the same global batch of 4 per step, drawn by
(seed, step, slot) alone (fredsnet/datasets/pipeline.py). The two-process run gives slots
0-1 to process 0 and 2-3 to process 1; each computes the joint loss over its two samples
and DistributedDataParallel averages the two gradients. The one-process run uses
--accum 2: micro-batch 0 is slots 0-1, micro-batch 1 is slots 2-3, each loss is divided by
2 and the gradients add up, which is the same average. BatchNorm normalises over the same
two samples in both (each process's, each micro-batch's batch statistics), and the
initial weights come from the same seed. Dropout is off (--dropout 0): its masks are drawn
per process and could not match. So the parameters after every step are equal up to float
rounding: the gradient sum is taken in another order (gloo's allreduce, not autograd's
accumulation), a difference of ~1e-7 relative that Adam carries forward; the tolerance
below is far above that and far below the size of one step's update (lr 1e-3).

What is not compared: BatchNorm running statistics. The one-process run updates them after
each micro-batch (twice per step), while DDP keeps process 0's (it broadcasts its buffers
at each forward); they do not enter a training step's forward pass, only inference.
"""

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

import torch

from tests import helpers
from tests.test_train import _write_scenes

TOLERANCE = 1e-5  # absolute; parameters are ~0.1-1 and move ~3e-3 in 3 steps of lr 1e-3


def _torchrun_workaround():
    """Debian's torch 1.13 under Python 3.11: torchrun's default --redirects/--tee "0" parse
    to None (Std.from_str finds no zero flag when iterating an IntFlag) and it crashes;
    redirecting only stderr works and leaves stdout as it is."""
    from torch.distributed.elastic.multiprocessing.api import Std
    return ["--redirects", "2", "--tee", "2"] if Std.from_str("0") is None else []


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _parameters(path):
    ck = torch.load(path, map_location="cpu")
    from fredsnet.model import FreDSNet
    from fredsnet.model_config import ModelConfig
    names = {n for n, _ in FreDSNet(ModelConfig.from_json(ck["config"])).named_parameters()}
    return {k: v for k, v in ck["model"].items() if k in names}, ck


class TrainDdpTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.data = os.path.join(cls.tmp, "scenes")
        os.makedirs(cls.data)
        _write_scenes(cls.data, 6)
        cls.times = {}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)
        print("\ntrain_ddp timings: %s" % ", ".join("%s %.1f s" % kv for kv in cls.times.items()))

    def common(self, out):
        return ["--config", "tiny18", "--data", self.data, "--out", out, "--steps", "3",
                "--warmup", "1", "--lr", "1e-3", "--dropout", "0", "--batch", "4",
                "--log-every", "1", "--ckpt-every", "100", "--device", "cpu", "--workers", "0",
                "--threads", "1"]

    def one(self, name, *args):
        t = time.time()
        r = helpers.run_tool("train.py", *args)
        self.times[name] = time.time() - t
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return r.stdout

    def two(self, name, *args):
        env = dict(os.environ, OMP_NUM_THREADS="1")
        cmd = [sys.executable, "-m", "torch.distributed.run", "--nnodes", "1",
               "--nproc_per_node", "2", "--master_addr", "127.0.0.1",
               "--master_port", str(_free_port())] + _torchrun_workaround() + [
            os.path.join(helpers.TOOLS, "train.py")]
        t = time.time()
        r = subprocess.run(cmd + list(args), capture_output=True, text=True, cwd=helpers.TOOLS,
                           env=env, timeout=300)
        self.times[name] = time.time() - t
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("2 processes (gloo)", r.stdout)
        return r.stdout

    def test_two_processes_match_one_with_accumulation(self):
        one = os.path.join(self.tmp, "one")
        self.one("one process --accum 2", *self.common(one), "--accum", "2")
        two = os.path.join(self.tmp, "two")
        out = self.two("torchrun 2 processes", *self.common(two))
        self.assertEqual(out.count("stopped at step 3 of 3"), 1)  # process 0 reports
        whole = os.path.join(self.tmp, "whole")
        self.one("one process, batch of 4 at once", *self.common(whole))

        a, ck_a = _parameters(os.path.join(one, "last.pt"))
        b, ck_b = _parameters(os.path.join(two, "last.pt"))
        c, _ = _parameters(os.path.join(whole, "last.pt"))
        self.assertEqual((ck_a["step"], ck_b["step"]), (3, 3))
        self.assertEqual(sorted(a), sorted(b))
        worst = max(float((a[k] - b[k]).abs().max()) for k in a)
        moved = max(float((a[k] - v).abs().max()) for k, v in _parameters_at_init(a).items())
        # The comparison can tell semantics apart: one loss over all four samples (batch
        # statistics, berHu thresholds and class weighting over 4) is another run.
        other = max(float((a[k] - c[k]).abs().max()) for k in a)
        print("\nDDP vs accumulation: max |weight difference| %.3g; largest weight change "
              "%.3g; vs one micro-batch of 4: %.3g" % (worst, moved, other))
        self.assertLess(worst, TOLERANCE)
        self.assertGreater(moved, 50 * TOLERANCE)  # the runs did train
        self.assertGreater(other, 10 * TOLERANCE)
        # The logged losses are the same averages too.
        rows = []
        for run in (one, two):
            with open(os.path.join(run, "log.csv")) as f:
                rows.append([float(line.split(",")[3]) for line in f.read().split("\n")[1:]
                             if line])
        self.assertEqual(len(rows[0]), 3)
        for x, y in zip(*rows):
            self.assertAlmostEqual(x, y, delta=1e-4 * abs(x))

        # Stopped by --max-minutes under torchrun after one step, resumed as one process
        # with --accum 2: the same three steps.
        split = os.path.join(self.tmp, "split")
        self.two("torchrun, stopped after 1 step", *self.common(split), "--max-minutes", "1e-9")
        self.assertEqual(torch.load(os.path.join(split, "last.pt"))["step"], 1)
        self.one("resumed as one process", "--resume", "--out", split, "--accum", "2",
                 "--threads", "1")
        d, ck_d = _parameters(os.path.join(split, "last.pt"))
        self.assertEqual(ck_d["step"], 3)
        self.assertLess(max(float((a[k] - d[k]).abs().max()) for k in a), TOLERANCE)


def _parameters_at_init(like):
    """The seed's initial parameters (the runs start from them)."""
    from fredsnet import configs
    from fredsnet.model import FreDSNet
    torch.manual_seed(1)
    cfg = configs.get("tiny18")
    cfg.input_h, cfg.input_w = 32, 64
    m = FreDSNet(cfg)
    with torch.no_grad():
        m.DepthEstimator.outDepthConv.Conv.bias.fill_(2.5)
    sd = m.state_dict()
    return {k: sd[k] for k in like}


if __name__ == "__main__":
    unittest.main()
