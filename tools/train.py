#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Trains FreDSNet (any configuration) on scenegen folders and real panorama datasets.

  train.py --config lite --data DIR --out RUN [--val DIR] [--steps N] [--max-minutes M]
  train.py --config lite --data scenegen:S:1 --data stanford2d3d:D/area_[12346]:2 ...
  train.py --resume --out RUN [--max-minutes M]          # carries on where RUN stopped
  train.py --init RUN/last.pt --data DIR_512 --out RUN2  # fine-tune at another input size
  torchrun --nproc_per_node 4 tools/train.py ...         # one process per GPU (DDP)

--device auto uses CUDA when there is a GPU; --amp adds mixed precision (float16 with loss
scaling on CUDA, bfloat16 on CPU). --data KIND:PATH[:WEIGHT] may be given several times
(kinds: scenegen, stanford2d3d, matterport3d60, structured3d; a plain PATH is scenegen);
each sample of a batch comes from a source drawn by weight. --batch is the global batch:
under torchrun each of W processes trains on batch/W samples of it, and --accum K splits a
process's share into K micro-batches whose gradients add up, so W x K is what the
per-micro-batch loss sees (a one-process run with --accum W reproduces a W-process run).

Runs are resumable: RUN/last.pt holds the weights, the optimiser, the loss scaler, the step,
the class weights, the random states and the arguments, written atomically (by process 0)
every --ckpt-every steps and on exit (also on SIGINT/SIGTERM or when --max-minutes is up).
Every random choice of a step is drawn from seeds of (--seed, step), so a resumed run takes
exactly the steps an uninterrupted one would, with any number of loader workers. The
network is fully convolutional and its spectral weights are 1x1, so one set of weights runs
at any input size that is a multiple of 32; the exported file records the size it is meant
for (--export-size). docs/TRAINING.md has the details.
"""

import argparse
import contextlib
import copy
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

from fredsnet import configs, distributed, export  # noqa: E402
from fredsnet.datasets import DataError, open_source, parse_spec  # noqa: E402
from fredsnet.datasets.common import evenly_spaced  # noqa: E402
from fredsnet.datasets.pipeline import (Mixture, StepBatches, TrainSet, collate,  # noqa: E402
                                        to_tensors, worker_init)
from fredsnet.losses import PAPER_ALPHA, JointLoss, class_weights  # noqa: E402
from fredsnet.model import FreDSNet  # noqa: E402
from fredsnet.model_config import ModelConfig  # noqa: E402
from fredsnet.train_state import (TrainError, pick_amp, pick_device, save_checkpoint,  # noqa: E402
                                  set_rng_state, step_seed)

FLOOR = "floor"
# Settings a resumed run takes from this invocation rather than from the run: where and how
# long it runs, not what it computes (`out` too: a run folder may have been moved or copied,
# and its log must follow its checkpoint). (steps, amp, data and accum only when given.)
RESUME_OVERRIDES = ("out", "max_minutes", "export", "export_size", "threads", "val", "val_every",
                    "val_limit", "device", "workers", "cache")
RESUME_IF_GIVEN = ("steps", "amp", "amp_dtype", "data", "accum", "sync_bn")


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--config", help="named configuration (%s)" % ", ".join(configs.NAMES))
    p.add_argument("--init", help="start from a checkpoint (.pt) or model file (.safetensors)")
    p.add_argument("--resume", action="store_true", help="continue RUN/last.pt")
    p.add_argument("--data", action="append",
                   help="training source KIND:PATH[:WEIGHT] or a scenegen PATH; repeatable; "
                        "PATH may be a glob pattern")
    p.add_argument("--val", action="append",
                   help="held-out source, as --data (weights ignored); repeatable, metrics "
                        "are reported per source")
    p.add_argument("--val-limit", type=int, default=100, help="frames per validation source")
    p.add_argument("--out", required=True, help="run folder")
    p.add_argument("--steps", type=int,
                   help="steps of the LR schedule (default 6000; on --resume, a new total "
                        "re-fits the rest of the cosine decay to it)")
    p.add_argument("--batch", type=int, default=8,
                   help="global batch: split evenly over the torchrun processes")
    p.add_argument("--accum", type=int,
                   help="micro-batches per process and step, gradients summed (default 1)")
    p.add_argument("--size", type=int, nargs=2, metavar=("H", "W"),
                   help="training input size (default: the first scenegen source's, else "
                        "the configuration's)")
    p.add_argument("--lr", type=float, default=2e-3)
    p.add_argument("--warmup", type=int, default=100)
    p.add_argument("--weight-decay", type=float, default=1e-4)
    p.add_argument("--alpha", type=float, nargs=4, default=list(PAPER_ALPHA))
    p.add_argument("--colour", type=float, default=0.2, help="colour jitter strength")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--dropout", type=float,
                   help="probability of the W-conv dropouts while training (the architecture's "
                        "is 0.5); inference never drops")
    p.add_argument("--device", choices=("auto", "cpu", "cuda"), default="auto",
                   help="auto: cuda when torch sees a GPU")
    p.add_argument("--amp", action=argparse.BooleanOptionalAction, default=None,
                   help="mixed precision (autocast; float16 + GradScaler on CUDA, bfloat16 on CPU)")
    p.add_argument("--amp-dtype", choices=("auto", "fp16", "bf16"),
                   help="autocast type (auto: fp16 on CUDA, bf16 on CPU)")
    p.add_argument("--sync-bn", action=argparse.BooleanOptionalAction, default=None,
                   help="SyncBatchNorm across the processes (CUDA with torchrun only); default: "
                        "each process normalises over its own micro-batch")
    p.add_argument("--workers", type=int, default=-1,
                   help="data loader worker processes per training process (-1: 0 on CPU, "
                        "up to 8 on CUDA)")
    p.add_argument("--cache", help="folder for decoded, resized samples of the real datasets")
    p.add_argument("--freq-samples", type=int, default=100,
                   help="samples per real dataset that the class weights are counted over")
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
    for key in ("batch", "accum", "steps", "log_every", "ckpt_every"):
        v = getattr(args, key)
        if v is not None and v < 1:
            p.error("--%s must be at least 1" % key.replace("_", "-"))
    if args.seed < 0:
        p.error("--seed must not be negative")
    return args


def lr_at(step, args):
    if step < args.warmup:
        return args.lr * (step + 1) / args.warmup
    t = min(1.0, (step - args.warmup) / max(1, args.steps - args.warmup))
    return args.lr * (0.03 + 0.97 * 0.5 * (1.0 + math.cos(math.pi * t)))


def init_config(args):
    """The configuration the run starts from (its input size is set from the data later)."""
    if args.init:
        if not os.path.isfile(args.init):
            raise TrainError("--init %s: no such file" % args.init)
        if args.init.endswith(".pt"):
            return ModelConfig.from_json(torch.load(args.init, map_location="cpu")["config"])
        return export.read_config(args.init)
    try:
        return configs.get(args.config)
    except KeyError as e:
        raise TrainError(str(e.args[0]))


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


def freeze_unused(model):
    """requires_grad off for the parameters the forward pass never reads (the checkpoint's
    unused BatchNorms and PReLUs, alphas.0): they would never get a gradient, which
    DistributedDataParallel takes for an error. Returns how many were frozen."""
    sd = model.state_dict(keep_vars=True)
    used = {id(sd[name]) for name in model.used_names()}
    n = 0
    for p in model.parameters():
        if id(p) not in used:
            p.requires_grad_(False)
            n += 1
    return n


def resolve_size(args, specs, cfg):
    if args.size:
        h, w = args.size
        if h <= 0 or w <= 0 or h % 32 or w % 32:
            raise TrainError("--size %d %d: both must be positive multiples of 32" % (h, w))
        return (h, w), None
    return None, (cfg.input_h, cfg.input_w)


def open_sources(specs, size, fallback, args, limit=0, what="--data"):
    """Opens every source; the training size is `size`, else the first scenegen source's,
    else `fallback`. Returns (sources, size)."""
    opened = [None] * len(specs)
    for i, spec in enumerate(specs):
        if spec.kind == "scenegen":
            opened[i] = open_source(spec, None, limit=limit)
            if size is None:
                size = opened[i].native
    if size is None:
        size = fallback
    for i, spec in enumerate(specs):
        if opened[i] is None:
            opened[i] = open_source(spec, size, cache=args.cache)
        else:
            opened[i].size = tuple(size)
    for spec, src in zip(specs, opened):
        if src.size[0] % 32 or src.size[1] % 32:
            raise TrainError("%s %s: the input size %dx%d is not a multiple of 32 (give --size)"
                             % (what, spec.label(), src.size[1], src.size[0]))
    return opened, tuple(size)


def mixture_frequencies(sources, weights, num_classes, limit):
    """Pixel frequency of each class in what the batches draw: per labelled source, weighted
    by the sources' weights (a depth-only source has no say)."""
    labelled = [(s, w) for s, w in zip(sources, weights) if s.has_labels]
    if not labelled:
        return np.zeros(num_classes)
    freqs = []
    for s, w in labelled:
        counts = s.class_counts(num_classes, limit)
        freqs.append((counts.astype(np.float64) / max(1, counts.sum()), w))
    if len(freqs) == 1:
        return freqs[0][0]
    total = sum(w for _, w in freqs)
    return sum(f * w for f, w in freqs) / total


def validate(model, src, indices, device, batch=8):
    from fredsnet import metrics  # written beside this tool; only needed for --val

    cfg = model.cfg
    m = metrics.Metrics(cfg.num_classes, cfg.class_names.index(FLOOR))
    model.eval()
    with torch.no_grad():
        for at in range(0, len(indices), batch):
            samples = [src.load(i) for i in indices[at:at + batch]]
            rgb = torch.stack([to_tensors(s)[0] for s in samples]).to(device)
            d, logits = model(rgb)
            d = d[:, 0].float().cpu().numpy()
            lab = logits.argmax(1).cpu().numpy().astype(np.uint8)
            for k, s in enumerate(samples):
                m.add_frame(d[k], s["depth"], lab[k], s["labels"])
    model.train()
    return m.result()


def worker_count(args, device, world):
    if args.workers >= 0:
        return args.workers
    if device.type != "cuda":
        return 0
    return max(1, min(8, (os.cpu_count() or 2) // max(1, world.local_size) - 1))


def data_error_text(e):
    """One line for a DataError, also when a loader worker raised it (then torch wraps the
    worker's traceback into the message)."""
    text = str(e)
    if "Original Traceback" in text:
        lines = [ln for ln in text.strip().split("\n") if ln.strip()]
        last = lines[-1]
        head, sep, tail = last.partition(": ")
        text = tail if sep and head.endswith("Error") else last
    return text


def main(argv):
    args = parse_args(argv)
    world = distributed.from_env()
    try:
        run(args, world)
    except DataError as e:
        sys.stderr.write("train.py: data error: %s\n" % data_error_text(e))
        sys.exit(1)
    except TrainError as e:
        sys.stderr.write("train.py: %s\n" % e)
        sys.exit(2)
    finally:
        distributed.shutdown()


def run(args, world):
    last = os.path.join(args.out, "last.pt")
    ck = None
    if args.resume:
        if not os.path.exists(last):
            raise TrainError("%s: nothing to resume" % last)
        ck = torch.load(last, map_location="cpu")
        saved = dict(ck["args"])
        # The run's own settings win, except where and how long to go on this time.
        for key in RESUME_OVERRIDES:
            saved[key] = getattr(args, key)
        for key in RESUME_IF_GIVEN:
            if getattr(args, key) is not None:
                saved[key] = getattr(args, key)
        if isinstance(saved.get("data"), str):  # runs from before --data could repeat
            saved["data"] = [saved["data"]]
        for key, default in (("accum", 1), ("amp", False), ("amp_dtype", None), ("size", None),
                             ("sync_bn", False), ("freq_samples", 100)):
            saved.setdefault(key, default)
        args = argparse.Namespace(**saved)
        args.resume = True
    elif args.steps is None:
        args.steps = 6000
    if args.accum is None:
        args.accum = 1
    args.amp = bool(args.amp)
    args.sync_bn = bool(args.sync_bn)
    if args.batch % (world.size * args.accum):
        raise TrainError("--batch %d does not split into %d processes x %d micro-batches"
                         % (args.batch, world.size, args.accum))

    device = pick_device(args, world)
    amp_dtype, use_scaler = pick_amp(args, device)
    if args.sync_bn and not (device.type == "cuda" and world.enabled):
        raise TrainError("--sync-bn needs CUDA and several processes (torchrun)")
    backend = distributed.init(world, device)
    torch.set_num_threads(args.threads)
    if device.type == "cuda":
        torch.backends.cudnn.benchmark = True  # one input size all run long
    main_proc = world.main
    if main_proc:
        os.makedirs(args.out, exist_ok=True)

    # Data.
    specs = [parse_spec(t) for t in args.data]
    val_specs = [parse_spec(t) for t in (args.val or [])]
    base_cfg = ModelConfig.from_json(ck["config"]) if ck is not None else init_config(args)
    size, fallback = resolve_size(args, specs, base_cfg)
    sources, size = open_sources(specs, size, fallback, args)
    if base_cfg.num_classes != 14 and any(s.kind != "scenegen" for s in specs):
        raise TrainError("the real datasets are mapped to the 14 classes of docs/FREDSNET.md; "
                         "this configuration has %d" % base_cfg.num_classes)
    for spec, src in zip(specs, sources):
        src.load(0)  # a wrong layout or encoding fails here, not hours into the run
    vals = []
    if val_specs:
        val_sources, _ = open_sources(val_specs, size, size, args, limit=args.val_limit,
                                      what="--val")
        for spec, src in zip(val_specs, val_sources):
            idx = (list(range(len(src))) if spec.kind == "scenegen"
                   else evenly_spaced(len(src), args.val_limit))
            src.load(idx[0])
            vals.append((spec.label(), src, idx))

    # Model.
    if ck is not None:
        model = FreDSNet(ModelConfig.from_json(ck["config"]))
        model.load_state_dict(ck["model"])
    else:
        torch.manual_seed(args.seed)  # the initial weights, so a run is repeatable by seed
        model = build_model(args, size)
    if args.dropout is not None:
        for m in model.modules():
            if isinstance(m, torch.nn.Dropout):
                m.p = args.dropout
    cfg = model.cfg
    if (cfg.input_h, cfg.input_w) != tuple(size):
        raise TrainError("the run's model is %dx%d, the data %dx%d (give --size)"
                         % (cfg.input_w, cfg.input_h, size[1], size[0]))
    freeze_unused(model)
    model.to(device)
    model.train()
    net = model
    if world.enabled:
        if args.sync_bn:
            net = torch.nn.SyncBatchNorm.convert_sync_batchnorm(net)
        net = torch.nn.parallel.DistributedDataParallel(
            net, device_ids=[device.index] if device.type == "cuda" else None)
        # Validation, checkpoints and export read the module itself.
        model = net.module

    weights = [s.weight for s in specs]
    if ck is not None and "class_freq" in ck:
        freq = np.asarray(ck["class_freq"], dtype=np.float64)
    else:
        freq = None
        if main_proc:
            freq = mixture_frequencies(sources, weights, cfg.num_classes, args.freq_samples)
        freq = distributed.broadcast(freq)
    loss_fn = JointLoss(class_weights(freq), args.alpha, unknown_class=0)
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    scaler = torch.cuda.amp.GradScaler(enabled=use_scaler)
    step, best = 0, None
    if ck is not None:
        opt.load_state_dict(ck["opt"])
        if use_scaler and ck.get("scaler"):
            scaler.load_state_dict(ck["scaler"])
        set_rng_state(ck.get("rng"), device)
        step, best = ck["step"], ck.get("best")

    stop = {"flag": False}

    def on_signal(signum, frame):
        stop["flag"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    workers = worker_count(args, device, world)
    mixture = Mixture(sources, weights)
    loader_args = dict(batch_sampler=StepBatches(step, args.steps, args.batch, world.rank,
                                                 world.size),
                       num_workers=workers, collate_fn=collate, worker_init_fn=worker_init,
                       pin_memory=device.type == "cuda")
    if workers:
        loader_args["prefetch_factor"] = 4
    loader = torch.utils.data.DataLoader(TrainSet(mixture, args.seed, args.colour, size[1]),
                                         **loader_args)

    writer = log = None
    if main_proc:
        log_path = os.path.join(args.out, "log.csv")
        new_log = not os.path.exists(log_path)
        log = open(log_path, "a", newline="")
        writer = csv.writer(log)
        if new_log:
            writer.writerow(["step", "wall_s", "lr", "total", "seg", "dep", "mar", "obj",
                             "samples_per_s"])
        report_start(args, world, device, backend, amp_dtype, use_scaler, workers, specs,
                     sources, mixture, vals, model, size, step, last)

    per_process = args.batch // world.size
    micro = per_process // args.accum
    autocast = (lambda: torch.autocast(device.type, dtype=amp_dtype)) if amp_dtype else \
        contextlib.nullcontext
    t_start = time.time()
    t_log, run_sum, run_steps = time.time(), {}, 0
    batches = iter(loader)
    while step < args.steps:
        for g in opt.param_groups:
            g["lr"] = lr_at(step, args)
        # Dropout draws from the global generator: seeding it per step makes a resumed run
        # take the same steps as an uninterrupted one.
        torch.manual_seed(step_seed(args.seed, step, world.rank))
        batch = next(batches)
        rgb = batch["rgb"].to(device, non_blocking=True)
        depth = batch["depth"].to(device, non_blocking=True)
        labels = batch["labels"].to(device, non_blocking=True)
        opt.zero_grad(set_to_none=True)
        for k in range(args.accum):
            part = slice(k * micro, (k + 1) * micro)
            # Gradients are exchanged once per step, after the last micro-batch.
            sync = k == args.accum - 1 or not world.enabled
            with (contextlib.nullcontext() if sync else net.no_sync()):
                with autocast():
                    d, logits = net(rgb[part])
                # The loss in float32: its thresholds and maxima are batch statistics.
                terms = loss_fn(d.float(), logits.float(), depth[part], labels[part])
                total = terms["total"] if args.accum == 1 else terms["total"] / args.accum
                scaler.scale(total).backward()
            for key, v in terms.items():
                run_sum[key] = run_sum.get(key, 0.0) + v.detach() / args.accum
        scaler.unscale_(opt)
        torch.nn.utils.clip_grad_norm_(model.parameters(), 5.0)
        scaler.step(opt)
        scaler.update()
        step += 1
        run_steps += 1
        if step % args.log_every == 0:
            keys = ("total", "seg", "dep", "mar", "obj")
            sums = distributed.all_sum(torch.stack([torch.as_tensor(run_sum[k], device=device,
                                                                    dtype=torch.float32)
                                                    for k in keys]))
            mean = {k: float(v) / (run_steps * world.size) for k, v in zip(keys, sums)}
            now = time.time()
            sps = run_steps * args.batch / (now - t_log)  # includes validation and checkpoints
            if main_proc:
                writer.writerow([step, round(now - t_start, 1), "%.3g" % lr_at(step - 1, args)]
                                + ["%.5g" % mean[k] for k in keys] + ["%.2f" % sps])
                log.flush()
                print("step %d lr %.2e loss %.4f (seg %.4f dep %.4f mar %.4f obj %.4f) "
                      "%.1f samples/s" % (step, lr_at(step - 1, args), mean["total"],
                                          mean["seg"], mean["dep"], mean["mar"], mean["obj"],
                                          sps), flush=True)
            t_log, run_sum, run_steps = now, {}, 0
        if main_proc and vals and args.val_every and step % args.val_every == 0:
            for label, src, idx in vals:
                r = validate(model, src, idx, device)
                print("val step %d %s: %s" % (step, label, json.dumps(
                    {k: round(v, 4) for k, v in r.items() if isinstance(v, float)})), flush=True)
                with open(os.path.join(args.out, "val.jsonl"), "a") as f:
                    f.write(json.dumps(dict(r, step=step, source=label)) + "\n")
        if main_proc and step % args.ckpt_every == 0:
            save_checkpoint(last, model, opt, scaler, step, args, best, freq, device)
        over_time = bool(args.max_minutes) and time.time() - t_start > args.max_minutes * 60
        if distributed.any_true(stop["flag"] or over_time, device):
            break
    del batches
    if main_proc:
        save_checkpoint(last, model, opt, scaler, step, args, best, freq, device)
        print("train: stopped at step %d of %d after %.1f min; checkpoint %s"
              % (step, args.steps, (time.time() - t_start) / 60, os.path.abspath(last)),
              flush=True)
        log.close()
        if args.export:
            write_export(args, model, step)
    distributed.barrier()


def report_start(args, world, device, backend, amp_dtype, use_scaler, workers, specs, sources,
                 mixture, vals, model, size, step, last):
    name = torch.cuda.get_device_name(device) if device.type == "cuda" else "CPU"
    amp = ("off" if amp_dtype is None else "%s%s" % (str(amp_dtype).replace("torch.", ""),
                                                       " with loss scaling" if use_scaler else ""))
    print("train: %s, %d process%s%s on %s (%s), AMP %s, %d loader worker%s per process"
          % (args.out, world.size, "es" if world.size > 1 else "",
             " (%s)" % backend if backend else "", device, name, amp, workers,
             "" if workers == 1 else "s"), flush=True)
    for spec, src, p in zip(specs, sources, mixture.probabilities):
        print("train: data %s: %d samples, weight %g (%.0f %% of samples)%s"
              % (spec.label(), len(src), spec.weight, 100 * p,
                 "" if src.has_labels else ", depth only (no labels)"), flush=True)
    for label, src, idx in vals:
        print("train: val %s: %d of %d samples" % (label, len(idx), len(src)), flush=True)
    print("train: input %dx%d, %d parameters, batch %d = %d process%s x %d micro-batch%s of %d, "
          "step %d of %d" % (size[1], size[0], sum(p.numel() for p in model.parameters()),
                             args.batch, world.size, "es" if world.size > 1 else "", args.accum,
                             "es" if args.accum > 1 else "",
                             args.batch // world.size // args.accum, step, args.steps),
          flush=True)
    print("train: checkpoint %s (every %d steps and at the end), log %s%s%s"
          % (os.path.abspath(last), args.ckpt_every,
             os.path.abspath(os.path.join(args.out, "log.csv")),
             ", validation %s" % os.path.abspath(os.path.join(args.out, "val.jsonl"))
             if vals else "",
             ", model file %s at the end" % os.path.abspath(args.export) if args.export else ""),
          flush=True)


def write_export(args, model, step):
    out = copy.deepcopy(model).cpu().eval()
    if args.export_size:
        out.cfg.input_h, out.cfg.input_w = args.export_size
    specs = [parse_spec(t) for t in args.data]
    if len(specs) == 1 and specs[0].kind == "scenegen":
        data = os.path.normpath(specs[0].path)  # as before there were other kinds
    else:
        data = ", ".join("%s:%s:%g" % (s.kind, os.path.normpath(s.path), s.weight) for s in specs)
    n = export.export(out, args.export, {
        "source": "trained by tools/train.py",
        "data": data,
        "recipe": "config %s, %d of %d steps, batch %d, lr %g, dropout %s%s" % (
            args.config or "of --init", step, args.steps, args.batch, args.lr,
            "0.5" if args.dropout is None else "%g" % args.dropout,
            ", from %s" % os.path.basename(args.init) if args.init else ""),
        "tool": "tools/train.py"})
    print("train: wrote %s (%d tensors, input %dx%d)" % (os.path.abspath(args.export), n,
                                                        out.cfg.input_w, out.cfg.input_h),
          flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
