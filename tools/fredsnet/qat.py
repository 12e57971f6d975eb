# SPDX-License-Identifier: Apache-2.0
"""Quantisation-aware forward pass of FreDSNet for the int8 engine (docs/QUANTISATION.md).

`QatNet(model, acts, convs)` runs the model's own parameters through the int8 graph of
src/nn/fredsnet_builder.cpp (GraphMode::kInt8, "spectral": "float") with every int8 tensor
fake-quantised where the engine quantises it:

- activations: (scale, zero point) per engine tensor name (`acts`, as the int8 file's
  `quantisation.activations`), round half away from zero, clamp to [-128, 127] (ReLU outputs
  to [z, 127]), dequantised as (q - z) * s;
- convolutions: BatchNorm folded in float64 from its running statistics (frozen) as
  quantize.folded, the folded weight symmetric int8 per output channel (conv_ll and conv_gl
  share one scale), the bias rounded to its int32 grid s_in * s_w;
- the operators without weights as the engine runs them: the half-pixel resizes (whose
  weights 1/4, 3/4, 1/2 are exact in Q11), the heads' align-corners resize-sum with the
  engine's Q11 tap weights and one rounding, the residual / learned-scalar adds and the
  FastFC PReLU add each rounded once into their own tensor;
- Spectra as the float island: int8 `conv_gg.a` dequantised, fp32 rfft2, fp32 midConv (its
  fp32 weights, BN from running statistics), fp32 irfft2, `+ a`, quantised to `conv_gg.irfft`;
- the depth head as "depth_head": "float" (int8 mediators, fp32 sum, outDepthConv with its
  int8 weights and int32 bias as real values) or "int8".

Not simulated: the difference between requantising an exact int32 accumulator with an
integer multiplier (the engine) and rounding the float32 product of dequantised values
(here), which moves a value across a rounding boundary only when it lies within float32
error of it. Gradients pass the roundings straight through (inside the clamp range).
"""

import copy
import math
import time
from typing import Dict, List, Sequence, Tuple

import numpy as np
import torch
import torch.nn.functional as F

BN_EPS = 1e-5
RESIZE_ONE = 2048  # Q11 tap weights of the int8 resize kernels


def round_half_away(v: torch.Tensor) -> torch.Tensor:
    """qsim.round_half_away in torch (torch.round rounds ties to even, the engine away)."""
    return torch.sign(v) * torch.floor(torch.abs(v) + 0.5)


def ste_round(v: torch.Tensor) -> torch.Tensor:
    return v + (round_half_away(v) - v).detach()


def fake_quant(x: torch.Tensor, scale: float, zero_point: int, relu: bool = False):
    """Dequantised int8 value of x: (clamp(round(x / s) + z, qmin, 127) - z) * s, float32.

    The gradient is 1 where x lies inside the representable range, 0 where it saturates."""
    s = np.float32(scale)
    qmin = max(-128, zero_point) if relu else -128
    q = torch.clamp(round_half_away(x.detach() / float(s)) + zero_point, qmin, 127)
    out = (q - zero_point) * float(s)
    lo, hi = float(s) * (qmin - zero_point), float(s) * (127 - zero_point)
    xc = torch.clamp(x, lo, hi)
    return xc + (out - xc).detach()


def align_corners_matrix(n_in: int, n_out: int, q11: bool) -> torch.Tensor:
    """[n_out, n_in] bilinear align-corners interpolation along one axis, the source position
    computed in float32 as s8_resize_tap and torch do; with q11 the fraction is rounded to the
    int8 kernel's Q11 weight."""
    scale = np.float32(n_in - 1) / np.float32(n_out - 1) if n_out > 1 else np.float32(0)
    m = np.zeros((n_out, n_in), dtype=np.float64)
    for d in range(n_out):
        src = np.float32(scale * np.float32(d))
        i0 = min(int(src), n_in - 1)
        i1 = i0 + (1 if i0 < n_in - 1 else 0)
        l1 = np.float32(src - np.float32(i0))
        if q11:
            l1 = float(np.floor(np.float32(l1 * np.float32(RESIZE_ONE)) + 0.5)) / RESIZE_ONE
        m[d, i0] += 1.0 - float(l1)
        m[d, i1] += float(l1)
    return torch.from_numpy(m.astype(np.float32))


def up(x):
    return F.interpolate(x, scale_factor=2.0, mode="bilinear", align_corners=False)


def down(x):
    return F.interpolate(x, scale_factor=0.5, mode="bilinear", align_corners=False)


class QatNet(torch.nn.Module):
    """The int8 engine's graph over a FreDSNet's parameters, fake-quantised.

    acts: engine tensor name -> (scale, zero_point), e.g. the activations an int8 file holds
    (quantize.quantize's metadata). convs: the calibration document's `convs` list.
    `enabled = False` runs the same graph without any quantisation (the fp32 reference)."""

    def __init__(self, model, acts: Dict[str, Tuple[float, int]], convs: List[dict],
                 depth_head: str = "float"):
        super().__init__()
        if depth_head not in ("float", "int8"):
            raise ValueError("depth_head %r" % depth_head)
        self.model = model
        self.acts = {k: (float(np.float32(v[0])), int(v[1])) for k, v in acts.items()}
        self.convs = {c["store"]: c for c in convs}
        self.groups: Dict[str, List[str]] = {}
        for c in convs:
            self.groups.setdefault(c["group"] or c["store"], []).append(c["store"])
        self.depth_head = depth_head
        self.enabled = True
        # keep_vars: the Parameters themselves, under every name a shared module has (FastFC's
        # AF1 is also bnaf1.1), as the calibration document may use either.
        self._params = model.state_dict(keep_vars=True)
        self._resize_cache: Dict[Tuple[int, int, bool], torch.Tensor] = {}
        missing = [c[k] for c in convs for k in ("input", "output") if c[k] not in self.acts]
        if missing:
            raise ValueError("activations missing for %s" % sorted(set(missing))[:5])

    # -- parameters ---------------------------------------------------------------------
    def t(self, name: str) -> torch.Tensor:
        return self._params[name]

    def _folded(self, store: str):
        """(w, b) float32 with the BatchNorm folded in float64, as quantize.folded."""
        c = self.convs[store]
        w = self.t(store + ".weight")
        b = self.t(c["bias"]) if c["bias"] else torch.zeros(w.shape[0])
        if not c["bn"]:
            return w, b
        p = c["bn"]
        scale = self.t(p + ".weight").double() / torch.sqrt(
            self.t(p + ".running_var").double() + BN_EPS)
        w = (w.double() * scale.view(-1, 1, 1, 1)).float()
        b64 = b.double() * scale
        if not c["bn_scale_only"]:
            b64 = b64 + self.t(p + ".bias").double() - self.t(p + ".running_mean").double() * scale
        return w, b64.float()

    def _wscale(self, members, folded) -> torch.Tensor:
        amax = torch.stack([folded[m][0].detach().abs().flatten(1).max(1)[0] for m in members])
        amax = amax.max(0)[0]
        return torch.where(amax > 0, amax / 127.0, torch.ones_like(amax))

    def weights(self, stores: Sequence[str]):
        """Fake-quantised (weight, bias) of each store, in order: the int8 weights times their
        per-channel scale, the bias on its int32 grid (float64 s_in * s_w, as quantize_bias)."""
        folded = {s: self._folded(s) for s in stores}
        if not self.enabled:
            return [folded[s] for s in stores]
        out = []
        for s in stores:
            c = self.convs[s]
            members = self.groups[c["group"] or s]
            if any(m not in folded for m in members):
                raise ValueError("%s: the members of group %s are quantised together"
                                 % (s, c["group"]))
            sw = self._wscale(members, folded)
            w, b = folded[s]
            wq = torch.clamp(ste_round(w / sw.view(-1, 1, 1, 1)), -127, 127) * sw.view(-1, 1, 1, 1)
            s_in = self.acts[c["input"]][0]
            sb = (np.float64(s_in) * sw.double()).detach()
            bq = (ste_round(b.double() / sb) * sb).float()
            out.append((wq, bq))
        return out

    def fq(self, x, name: str, relu: bool = False):
        if not self.enabled:
            return x
        s, z = self.acts[name]
        return fake_quant(x, s, z, relu)

    # -- operators ----------------------------------------------------------------------
    def conv(self, store: str, x, out: str, k: int, stride: int = 1, circular: bool = False,
             act: str = "none", quant_out: bool = True):
        (w, b), = self.weights([store])
        return self._conv(x, w, b, store, out, k, stride, circular, act, quant_out)

    def _conv(self, x, w, b, store, out, k, stride, circular, act, quant_out=True):
        p = k // 2
        if circular and p:
            x = F.pad(x, (p, p, p, p), mode="circular")
            p = 0
        y = F.conv2d(x, w, b, stride, p)
        if act == "relu":
            y = F.relu(y)
        elif act == "prelu":
            y = F.prelu(y, self.t(self.convs[store]["prelu"]))
        return self.fq(y, out, act == "relu") if quant_out else y

    def circ(self, p: str, x, k: int, act: str, out: str = ""):
        return self.conv(p + ".Conv", x, out or p, k, circular=True, act=act)

    def wconv(self, p: str, x, act: str = "prelu"):
        x = self.circ(p + ".layer1.0", x, 1, act)
        x = self.circ(p + ".layer1.2", x, 3, act)
        return self.circ(p + ".layer1.4", x, 1, act)

    def resnet_block(self, p: str, x, stride: int):
        identity = x
        if p + ".downsample.0" in self.convs:
            identity = self.conv(p + ".downsample.0", x, p + ".downsample", 1, stride)
        a = self.conv(p + ".conv1", x, p + ".conv1", 3, stride, act="relu")
        last = self.conv(p + ".conv2", a, p + ".conv2", 3)
        return self.fq(F.relu(last + identity), p, relu=True)

    def backbone(self, x):
        p = "feature_extractor.encoder."
        enc = self.model.feature_extractor.encoder
        x = self.conv(p + "conv1", x, p + "conv1", 7, 2, act="relu")
        x = F.max_pool2d(x, 3, 2, 1)  # on int8 values: exact, keeps the input's parameters
        feats = []
        for s in range(1, 5):
            for b in range(len(getattr(enc, "layer%d" % s))):
                x = self.resnet_block("%slayer%d.%d" % (p, s, b), x, 2 if s > 1 and b == 0 else 1)
            feats.append(x)
        return feats

    def fourier_block(self, name: str, x):
        f = name + ".block.0"
        s = f + ".conv_gg"
        h = x.shape[1] // 2
        loc, glo = x[:, :h], x[:, h:]
        (wll, bll), (wgl, bgl) = self.weights([f + ".conv_ll", f + ".conv_gl"])
        lg1 = self._conv(x, torch.cat([wll, wgl], 1), bll + bgl, f + ".conv_ll",
                         f + ".conv_ll+gl", 3, 1, False, "prelu")
        out_loc = self.fq(lg1 + loc, f)
        lg = self.conv(f + ".conv_lg", loc, f + ".conv_lg", 3)
        a = self.conv(s + ".inConv.0", glo, s + ".a", 1, act="prelu")
        spectra = self.model.get_submodule(s)
        spec = torch.fft.rfft2(a)
        half = spec.shape[-1]
        g = torch.cat([spec.real, spec.imag], dim=-1)
        g = spectra.AF2(spectra.midConv[1](spectra.midConv[0](g)))
        r = torch.fft.irfft2(torch.complex(g[..., :half], g[..., half:]), s=a.shape[-2:]) + a
        t = self.fq(r, s + ".irfft")
        oc = self.conv(s + ".outConv", t, s + ".outConv", 1)
        pre = self.fq(lg + oc, f + ".bnaf2")
        out_glo = self.fq(F.prelu(pre, self.t(f + ".bnaf2.1.weight")) + glo, f)
        return torch.cat([out_loc, out_glo], 1)

    def _resize_matrix(self, n_in: int, n_out: int, q11: bool):
        key = (n_in, n_out, q11)
        if key not in self._resize_cache:
            self._resize_cache[key] = align_corners_matrix(n_in, n_out, q11)
        return self._resize_cache[key]

    def up_aligned(self, x, h: int, w: int, q11: bool):
        if x.shape[-2:] == (h, w):
            return x
        my = self._resize_matrix(x.shape[-2], h, q11)
        mx = self._resize_matrix(x.shape[-1], w, q11)
        return torch.einsum("yh,nchw,xw->ncyx", my, x, mx)

    def head_sum(self, p: str, feats, act: str, h: int, w: int, quantised: bool):
        head = self.model.get_submodule(p)
        q11 = quantised and self.enabled
        total = None
        for i, x in enumerate(feats):
            m = self.wconv("%s.ScaleMediator.%d" % (p, i), x, act)
            u = self.up_aligned(m, h, w, q11)
            total = u if total is None else total + head.alphas[i] * u
        return self.fq(total, p + ".sum") if quantised else total

    def forward(self, rgb: torch.Tensor):
        """rgb [N,3,H,W] in [0,1] -> (depth [N,1,H,W], logits [N,C,H,W]) as the engine gives
        them (logits dequantised from int8)."""
        m = self.model
        h, w = rgb.shape[-2:]
        x = self.fq((rgb - m._mean) / m._std, "input")
        x1, x2, x3, x4 = self.backbone(x)
        xs = [x1, x2, x3, x4]
        f = [self.fourier_block("Encoder.FB1", x1)]
        for i in range(1, 4):
            n = str(i)
            dn = self.fq(down(f[-1]), "Encoder.down" + n)
            c = self.wconv("Encoder.convB" + n, dn)
            t = self.fq(c + xs[i], "Encoder.convB%s.add" % n)
            f.append(self.fourier_block("Encoder.FB%d" % (i + 1), t))
        z = self.wconv("Encoder.convB4", f[3])
        dec = m.Decoder
        c = self.wconv("Decoder.convB4", z)
        d = [self.fourier_block("Decoder.FB4", self.fq(c + dec.alpha4 * f[3], "Decoder.convB4.add"))]
        for k in (3, 2, 1):
            n = str(k)
            u = self.wconv("Decoder.convB" + n, d[-1])
            upx = self.fq(up(u), "Decoder.up%s.resize" % n)
            t = self.fq(upx + getattr(dec, "alpha" + n) * f[k - 1], "Decoder.up" + n)
            d.append(self.fourier_block("Decoder.FB" + n, t))
        for uidx in (1, 2):
            p = "Decoder.U%d" % uidx
            c = self.wconv(p + ".0", d[-1])
            d.append(self.fourier_block(p + ".2", self.fq(up(c), p + ".up")))
        ssum = self.head_sum("SemanticSegmentator", d[1:6], "relu", h, w, True)
        logits = self.circ("SemanticSegmentator.outSemanticConv", ssum, 3, "relu")
        p = "DepthEstimator"
        if self.depth_head == "int8":
            dsum = self.head_sum(p, d[3:6], "prelu", h, w, True)
            depth = self.circ(p + ".outDepthConv", dsum, 3, "relu")
        else:
            # fp32 sum of the dequantised mediators; outDepthConv's weights are its int8 ones and
            # its bias sits on the grid of the file's DepthEstimator.sum scale.
            dsum = self.head_sum(p, d[3:6], "prelu", h, w, False)
            (wd, bd), = self.weights([p + ".outDepthConv.Conv"])
            depth = self._conv(dsum, wd, bd, p + ".outDepthConv.Conv", "", 3, 1, True, "relu",
                               quant_out=False)
        return depth, logits


def activation_table(acts_meta: Dict[str, dict]) -> Dict[str, Tuple[float, int]]:
    """An int8 file's `quantisation.activations` as QatNet's table."""
    return {k: (v["scale"], v["zero_point"]) for k, v in acts_meta.items()}


def lr_at(step: int, steps: int, lr: float, warmup: int) -> float:
    """Linear warm-up, then cosine decay to 3 % of lr (tools/train.py's schedule)."""
    if step < warmup:
        return lr * (step + 1) / warmup
    t = min(1.0, (step - warmup) / max(1, steps - warmup))
    return lr * (0.03 + 0.97 * 0.5 * (1.0 + math.cos(math.pi * t)))


def finetune(net: QatNet, data, steps: int, lr: float = 1e-4, batch: int = 8,
             warmup: int = 20, seed: int = 1, colour: float = 0.2, log=print,
             select=None, select_every: int = 0):
    """Trains `net.model`'s parameters through the fake-quantised graph.

    data: a scenes.SceneSet (training frames). The BatchNorm layers stay in inference mode
    (running statistics frozen: they are folded into the int8 weights, and the engine has no
    batch statistics); their affine parameters train, through the fold. No dropout (the
    graph has none). `select(step)` (every `select_every` steps and at the end) returns a
    score, lower better; the parameters of the best-scoring step are restored at the end.
    Returns (best step, best score, per-step log rows)."""
    from .augment import augment_batch
    from .losses import PAPER_ALPHA, JointLoss, class_weights
    from .scenes import depth_metres

    model = net.model
    model.eval()
    cfg = model.cfg
    loss_fn = JointLoss(class_weights(data.class_frequencies(cfg.num_classes)), PAPER_ALPHA)
    params = [p for p in model.parameters() if p.requires_grad]
    opt = torch.optim.AdamW(params, lr=lr, weight_decay=0.0)
    gen = torch.Generator().manual_seed(seed)
    best = (0, select(0) if select else None, copy.deepcopy(model.state_dict()))
    log("qat: step 0 score %s" % best[1])
    rows = []
    t0 = time.time()
    for step in range(steps):
        for g in opt.param_groups:
            g["lr"] = lr_at(step, steps, lr, warmup)
        idx = torch.randint(0, len(data), (batch,), generator=gen).numpy()
        rgb = torch.from_numpy(data.rgb[idx]).permute(0, 3, 1, 2).float() / 255.0
        depth = torch.from_numpy(depth_metres(data.depth[idx])).unsqueeze(1)
        labels = torch.from_numpy(data.labels[idx].astype(np.int64))
        rgb, depth, labels = augment_batch(rgb, depth, labels, gen, colour)
        d, logits = net(rgb)
        terms = loss_fn(d, logits, depth, labels)
        opt.zero_grad(set_to_none=True)
        terms["total"].backward()
        torch.nn.utils.clip_grad_norm_(params, 5.0)
        opt.step()
        rows.append({k: float(v) for k, v in terms.items()})
        done = step + 1
        if done % 10 == 0:
            mean = {k: sum(r[k] for r in rows[-10:]) / 10 for k in rows[-1]}
            log("qat: step %d lr %.2e loss %.4f (seg %.4f dep %.4f) %.1f s/step"
                % (done, lr_at(step, steps, lr, warmup), mean["total"], mean["seg"],
                   mean["dep"], (time.time() - t0) / done))
        if select and ((select_every and done % select_every == 0) or done == steps):
            score = select(done)
            log("qat: step %d score %.4f (best %.4f at step %d)" % (done, score, best[1], best[0]))
            if score < best[1]:
                best = (done, score, copy.deepcopy(model.state_dict()))
    if select:
        model.load_state_dict(best[2])
    return best[0], best[1], rows
