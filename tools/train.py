#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Trains FreDSNet (any configuration) on panonav-scenegen folders with the paper's joint loss.

  train.py --config lite --data DIR --out RUN [--val DIR] [--steps N] [--max-minutes M]
  train.py --resume --out RUN [--max-minutes M]          # carries on where RUN stopped
  train.py --init RUN/last.pt --data DIR_512 --out RUN2  # fine-tune at another input size

Runs are resumable: RUN/last.pt holds the weights, the optimiser, the step, the sampler's
random state and the arguments, written atomically every --ckpt-every steps and on exit
(also on SIGINT/SIGTERM or when --max-minutes is up). The network is fully convolutional and
its spectral weights are 1x1, so one set of weights runs at any input size that is a multiple
of 32; the exported file records the size it is meant for (--export-size).
"""

import argparse
import csv
import json
import math
import os
import signal
import sys
import time

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from fredsnet import configs, export  # noqa: E402
from fredsnet.augment import augment_batch  # noqa: E402
from fredsnet.losses import PAPER_ALPHA, JointLoss, class_weights  # noqa: E402
from fredsnet.model import FreDSNet  # noqa: E402
from fredsnet.model_config import ModelConfig  # noqa: E402
from fredsnet.scenes import SceneSet, depth_metres  # noqa: E402

FLOOR = "floor"


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--config", help="named configuration (%s)" % ", ".join(configs.NAMES))
    p.add_argument("--init", help="start from a checkpoint (.pt) or model file (.safetensors)")
    p.add_argument("--resume", action="store_true", help="continue RUN/last.pt")
    p.add_argument("--data", help="scenegen folder to train on")
    p.add_argument("--val", help="scenegen folder with held-out seeds")
    p.add_argument("--val-limit", type=int, default=100)
    p.add_argument("--out", required=True, help="run folder")
    p.add_argument("--steps", type=int,
                   help="steps of the LR schedule (default 6000; on --resume, a new total "
                        "re-fits the rest of the cosine decay to it)")
    p.add_argument("--batch", type=int, default=8)
    p.add_argument("--lr", type=float, default=2e-3)
    p.add_argument("--warmup", type=int, default=100)
    p.add_argument("--weight-decay", type=float, default=1e-4)
    p.add_argument("--alpha", type=float, nargs=4, default=list(PAPER_ALPHA))
    p.add_argument("--colour", type=float, default=0.2, help="colour jitter strength")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--dropout", type=float,
                   help="probability of the W-conv dropouts while training (the architecture's "
                        "is 0.5); inference never drops")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--max-minutes", type=float, default=0, help="stop (resumably) after this")
    p.add_argument("--ckpt-every", type=int, default=100)
    p.add_argument("--val-every", type=int, default=500)
    p.add_argument("--log-every", type=int, default=20)
    p.add_argument("--export", help="write the final model file here")
    p.add_argument("--export-size", type=int, nargs=2, metavar=("H", "W"),
                   help="input size recorded in the exported file (default: the data's)")
    args = p.parse_args(argv)
    if not args.resume and not (args.config or args.init):
        p.error("give --config or --init (or --resume)")
    if not args.resume and not args.data:
        p.error("--data is required")
    return args


def lr_at(step, args):
    if step < args.warmup:
        return args.lr * (step + 1) / args.warmup
    t = min(1.0, (step - args.warmup) / max(1, args.steps - args.warmup))
    return args.lr * (0.03 + 0.97 * 0.5 * (1.0 + math.cos(math.pi * t)))


def build_model(args, size):
    h, w = size
    if args.init:
        if args.init.endswith(".pt"):
            ck = torch.load(args.init, map_location="cpu")
            cfg = ModelConfig.from_json(ck["config"])
            state = ck["model"]
        else:
            cfg = export.read_config(args.init)
            state = export.load_model(args.init).state_dict()
        cfg.input_h, cfg.input_w = h, w
        model = FreDSNet(cfg)
        model.load_state_dict(state)
        return model
    cfg = configs.get(args.config)
    cfg.input_h, cfg.input_w = h, w
    model = FreDSNet(cfg)
    # Depth is ReLU(conv): start it at a plausible indoor distance instead of around zero,
    # where half the pixels would have no gradient.
    with torch.no_grad():
        model.DepthEstimator.outDepthConv.Conv.bias.fill_(2.5)
    return model


def batch_tensors(data, idx):
    rgb = torch.from_numpy(data.rgb[idx]).permute(0, 3, 1, 2).float() / 255.0
    depth = torch.from_numpy(depth_metres(data.depth[idx])).unsqueeze(1)
    labels = torch.from_numpy(data.labels[idx].astype(np.int64))
    return rgb, depth, labels


def validate(model, val, limit):
    from fredsnet import metrics  # written beside this tool; only needed for --val

    cfg = model.cfg
    m = metrics.Metrics(cfg.num_classes, cfg.class_names.index(FLOOR))
    model.eval()
    with torch.no_grad():
        for i in range(min(limit, len(val))):
            rgb, depth, labels = batch_tensors(val, [i])
            d, logits = model(rgb)
            m.add_frame(d[0, 0].numpy(), depth[0, 0].numpy(),
                        logits[0].argmax(0).numpy().astype(np.uint8), labels[0].numpy())
    model.train()
    return m.result()


def save_checkpoint(path, model, opt, step, gen, args, best):
    tmp = path + ".tmp"
    # "panonav_config" + "model" is what tools/convert_checkpoint.py reads.
    torch.save({"model": model.state_dict(), "opt": opt.state_dict(), "step": step,
                "config": model.cfg.to_json(), "panonav_config": json.loads(model.cfg.to_json()),
                "gen": gen.get_state(), "args": vars(args), "best": best}, tmp)
    os.replace(tmp, path)


def main(argv):
    args = parse_args(argv)
    torch.set_num_threads(args.threads)
    os.makedirs(args.out, exist_ok=True)
    last = os.path.join(args.out, "last.pt")
    ck = None
    if args.resume:
        if not os.path.exists(last):
            sys.exit("train.py: %s: nothing to resume" % last)
        ck = torch.load(last, map_location="cpu")
        saved = ck["args"]
        # The run's own settings win, except how long to go on for this time.
        for key in ("max_minutes", "export", "export_size", "threads", "val", "val_every",
                    "val_limit"):
            saved[key] = getattr(args, key)
        if args.steps is not None:
            saved["steps"] = args.steps
        args = argparse.Namespace(**saved)
        args.resume = True
    elif args.steps is None:
        args.steps = 6000

    data = SceneSet(args.data)
    size = data.size
    if ck is not None:
        cfg = ModelConfig.from_json(ck["config"])
        model = FreDSNet(cfg)
        model.load_state_dict(ck["model"])
    else:
        torch.manual_seed(args.seed)  # the initial weights, so a run is repeatable by seed
        model = build_model(args, size)
    if args.dropout is not None:
        for m in model.modules():
            if isinstance(m, torch.nn.Dropout):
                m.p = args.dropout
    model.train()
    cfg = model.cfg
    val = SceneSet(args.val, limit=args.val_limit) if args.val else None

    freq = data.class_frequencies(cfg.num_classes)
    loss_fn = JointLoss(class_weights(freq), args.alpha)
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    gen = torch.Generator().manual_seed(args.seed)
    step, best = 0, None
    if ck is not None:
        opt.load_state_dict(ck["opt"])
        gen.set_state(ck["gen"])
        step, best = ck["step"], ck.get("best")

    stop = {"flag": False}

    def on_signal(signum, frame):
        stop["flag"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    log_path = os.path.join(args.out, "log.csv")
    new_log = not os.path.exists(log_path)
    log = open(log_path, "a", newline="")
    writer = csv.writer(log)
    if new_log:
        writer.writerow(["step", "wall_s", "lr", "total", "seg", "dep", "mar", "obj",
                         "samples_per_s"])
    print("train: %s, %d scenes %dx%d, %d parameters, step %d of %d"
          % (args.out, len(data), size[1], size[0], sum(p.numel() for p in model.parameters()),
             step, args.steps), flush=True)
    t_start = time.time()
    t_log, run_sum, run_steps = time.time(), {}, 0
    while step < args.steps and not stop["flag"]:
        for g in opt.param_groups:
            g["lr"] = lr_at(step, args)
        # Dropout draws from the global generator: seeding it per step makes a resumed run
        # take the same steps as an uninterrupted one.
        torch.manual_seed(args.seed * 1000003 + step)
        idx = torch.randint(0, len(data), (args.batch,), generator=gen).numpy()
        rgb, depth, labels = augment_batch(*batch_tensors(data, idx), gen, args.colour)
        d, logits = model(rgb)
        terms = loss_fn(d, logits, depth, labels)
        opt.zero_grad(set_to_none=True)
        terms["total"].backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 5.0)
        opt.step()
        step += 1
        for k, v in terms.items():
            run_sum[k] = run_sum.get(k, 0.0) + float(v)
        run_steps += 1
        if step % args.log_every == 0:
            now = time.time()
            n = run_steps
            mean = {k: v / n for k, v in run_sum.items()}
            sps = n * args.batch / (now - t_log)  # includes validation and checkpoints
            writer.writerow([step, round(now - t_start, 1), "%.3g" % lr_at(step - 1, args)]
                            + ["%.5g" % mean[k] for k in ("total", "seg", "dep", "mar", "obj")]
                            + ["%.2f" % sps])
            log.flush()
            print("step %d lr %.2e loss %.4f (seg %.4f dep %.4f mar %.4f obj %.4f) %.1f samples/s"
                  % (step, lr_at(step - 1, args), mean["total"], mean["seg"], mean["dep"],
                     mean["mar"], mean["obj"], sps), flush=True)
            t_log, run_sum, run_steps = now, {}, 0
        if val is not None and args.val_every and step % args.val_every == 0:
            r = validate(model, val, args.val_limit)
            print("val step %d: %s" % (step, json.dumps({k: round(v, 4) for k, v in r.items()
                                                         if isinstance(v, float)})), flush=True)
            with open(os.path.join(args.out, "val.jsonl"), "a") as f:
                f.write(json.dumps(dict(r, step=step)) + "\n")
        if step % args.ckpt_every == 0:
            save_checkpoint(last, model, opt, step, gen, args, best)
        if args.max_minutes and time.time() - t_start > args.max_minutes * 60:
            break
    save_checkpoint(last, model, opt, step, gen, args, best)
    print("train: stopped at step %d of %d after %.1f min" % (step, args.steps,
                                                             (time.time() - t_start) / 60),
          flush=True)
    if args.export:
        model.eval()
        if args.export_size:
            model.cfg.input_h, model.cfg.input_w = args.export_size
        n = export.export(model, args.export, {
            "source": "trained by tools/train.py",
            "data": ", ".join(os.path.normpath(d) for d in str(args.data).split(",")),
            "recipe": "config %s, %d of %d steps, batch %d, lr %g, dropout %s%s" % (
                args.config or "of --init", step, args.steps, args.batch, args.lr,
                "0.5" if args.dropout is None else "%g" % args.dropout,
                ", from %s" % os.path.basename(args.init) if args.init else ""),
            "tool": "tools/train.py"})
        print("train: wrote %s (%d tensors, input %dx%d)" % (args.export, n, model.cfg.input_w,
                                                            model.cfg.input_h), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
