#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Times the PyTorch reference forward pass (eval, no_grad) on random weights.

    bench_torch.py --config published --threads 2 --frames 2 [--json]
"""

import argparse
import json
import sys
import time

import torch

from fredsnet import configs
from fredsnet.model import FreDSNet


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="published", choices=configs.NAMES)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--frames", type=int, default=2,
                    help="timed frames after one warm-up (the published model takes "
                         "seconds per frame on two cores)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    if args.threads < 1 or args.frames < 1:
        ap.error("--threads and --frames must be positive")

    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    cfg = configs.get(args.config)
    model = FreDSNet(cfg).eval()
    x = torch.rand(1, 3, cfg.input_h, cfg.input_w)
    with torch.no_grad():
        model(x)
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(args.frames):
            model(x)
        elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
    ms = 1000.0 * elapsed / args.frames
    busy = cpu / elapsed
    if busy < 0.8 * args.threads:
        # Other processes took the cores: the figure measures the machine, not the model.
        print("bench_torch: warning: %.2f of %d threads busy on average; timing inflated"
              % (busy, args.threads), file=sys.stderr)
    if args.json:
        print(json.dumps({"ms_per_frame": round(ms, 3), "threads": args.threads,
                          "frames": args.frames, "config": args.config}))
    else:
        print("%s %dx%d: %.1f ms/frame (%d threads, %d frames after warm-up)"
              % (args.config, cfg.input_w, cfg.input_h, ms, args.threads, args.frames))
    return 0


if __name__ == "__main__":
    sys.exit(main())
