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

The integer operators are reproduced exactly (exact=True, the default): each convolution's
int32 accumulator from the int8 inputs and weights (in float64, exact below 2^53), its
per-channel multiplier and shift (qsim.conv_requant_params) and PReLU's negative-side one,
the adds', resizes' and resize-sum's integer multipliers, all rounded in int64 as the
kernels round. What is float in the engine (the Spectra island, the fp32 depth head) is float
here too, in another order of operations, so a value within float32 error of a rounding
boundary after it may still round the other way (not seen on the frames measured:
docs/QUANTISATION.md). exact=False requantises the convolutions in float32 instead (the
float32 product of dequantised values rounded), which differs from the engine only at such
boundaries but then spreads through the low-resolution layers.

Gradients pass the roundings straight through (inside the clamp range) to the float32
computation of the same values.
"""

import copy
import math
import time
from typing import Dict, List, Sequence, Tuple

import numpy as np
import torch
import torch.nn.functional as F

from . import qsim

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


def resize_taps(n_in: int, n_out: int, align_corners: bool, scale_factor: float = 0.0):
    """(i0, i1, w0, w1) per output index: the source indices and integer Q11 weights of
    s8_resize_tap (float32 source position, the fraction rounded half away from zero to
    1/2048, w0 = 2048 - w1)."""
    if align_corners:
        scale = np.float32(n_in - 1) / np.float32(n_out - 1) if n_out > 1 else np.float32(0)
    else:
        scale = np.float32(1.0 / float(scale_factor))
    i0s, i1s, w0s, w1s = [], [], [], []
    for d in range(n_out):
        if align_corners:
            src = np.float32(scale * np.float32(d))
        else:
            src = np.float32(np.float32(scale * np.float32(np.float32(d) + np.float32(0.5)))
                             - np.float32(0.5))
            src = max(src, np.float32(0.0))
        i0 = min(int(src), n_in - 1)
        i1 = i0 + (1 if i0 < n_in - 1 else 0)
        l1 = np.float32(src - np.float32(i0))
        w1 = int(np.floor(np.float32(l1 * np.float32(RESIZE_ONE)) + 0.5))
        i0s.append(i0)
        i1s.append(i1)
        w0s.append(RESIZE_ONE - w1)
        w1s.append(w1)
    return (torch.tensor(i0s), torch.tensor(i1s), torch.tensor(w0s, dtype=torch.float64),
            torch.tensor(w1s, dtype=torch.float64))


def two_tap(x: torch.Tensor, taps, dim: int, scale: float = 1.0) -> torch.Tensor:
    """One axis of a bilinear resize: w0 x[i0] + w1 x[i1] (weights times `scale`, in x's
    dtype). Gathers, not a dense matrix product: the cost is that of the output."""
    i0, i1, w0, w1 = taps
    shape = [1] * x.dim()
    shape[dim] = -1
    w0 = (w0 * scale).to(x.dtype).view(shape)
    w1 = (w1 * scale).to(x.dtype).view(shape)
    return x.index_select(dim, i0) * w0 + x.index_select(dim, i1) * w1


def integer_conv2d(x: torch.Tensor, w: torch.Tensor, stride: int, pad: int) -> torch.Tensor:
    """Exact int64 sum of w * x for integer x in [-255, 255] and w in [-127, 127], from float32
    convolutions: a float32 sum of integers is exact while every partial sum stays below 2^24,
    which holds for any order when taps * 255 * 127 < 2^24 (518 taps); above that x is split
    as 16 * hi + lo (|hi| <= 16, 0 <= lo < 16), each half then below 2^24 up to 8256 taps."""
    taps = w[0].numel()
    if taps * 255 * 127 < 2 ** 24:
        return torch.round(F.conv2d(x.float(), w.float(), None, stride, pad)).to(torch.int64)
    if taps * 16 * 127 >= 2 ** 24:
        return F.conv2d(x.double(), w.double(), None, stride, pad).to(torch.int64)
    hi = torch.div(x, 16, rounding_mode="floor")
    lo = x - 16 * hi
    return (16 * torch.round(F.conv2d(hi.float(), w.float(), None, stride, pad)).to(torch.int64)
            + torch.round(F.conv2d(lo.float(), w.float(), None, stride, pad)).to(torch.int64))


def rounding_rshift(p: torch.Tensor, n: int) -> torch.Tensor:
    """qsim.rounding_rshift on int64 tensors: round(p / 2^n), ties away from zero."""
    return (p + (1 << (n - 1)) - (p < 0).to(torch.int64)) >> n


def on_shift(real: float, rshift: int) -> int:
    """A real factor as an integer multiplier on a given shift (s8_prelu_add_params' on_scale)."""
    m = int(math.floor(math.ldexp(abs(real), rshift) + 0.5))
    return -m if real < 0 else m


def up(x):
    return F.interpolate(x, scale_factor=2.0, mode="bilinear", align_corners=False)


def down(x):
    return F.interpolate(x, scale_factor=0.5, mode="bilinear", align_corners=False)


class QatNet(torch.nn.Module):
    """The int8 engine's graph over a FreDSNet's parameters, fake-quantised.

    acts: engine tensor name -> (scale, zero_point), e.g. the activations an int8 file holds
    (quantize.quantize's metadata). convs: the calibration document's `convs` list.
    `enabled = False` runs the same graph without any quantisation (the fp32 reference);
    `exact` as in the module's docstring."""

    def __init__(self, model, acts: Dict[str, Tuple[float, int]], convs: List[dict],
                 depth_head: str = "float", exact: bool = True):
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
        self.exact = exact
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
        return self._conv(x, w, b, [store], out, k, stride, circular, act, quant_out)

    def _conv(self, x, w, b, stores, out, k, stride, circular, act, quant_out=True):
        p = k // 2
        xp = x
        if circular and p:
            xp = F.pad(x, (p, p, p, p), mode="circular")
            p = 0
        y = F.conv2d(xp, w, b, stride, p)
        slopes = self.t(self.convs[stores[0]]["prelu"]) if act == "prelu" else None
        if act == "relu":
            y = F.relu(y)
        elif act == "prelu":
            y = F.prelu(y, slopes)
        if not quant_out or not self.enabled:
            return y
        if not self.exact:
            return self.fq(y, out, act == "relu")
        return self._int_conv(xp, stores, out, stride, p, act, slopes, y)

    def _int_conv(self, xp, stores, out, stride, pad, act, slopes, y):
        """The engine's integer convolution: int32 accumulator (integer_conv2d), per-channel
        multiplier and shift
        (qsim.conv_requant_params), PReLU's negative-side multiplier, one rounding."""
        c = self.convs[stores[0]]
        folded = {m: self._folded(m) for m in self.groups[c["group"] or stores[0]]}
        sw = self._wscale(list(folded), folded).detach()
        s_in = self.acts[c["input"]][0]
        wi, bi = [], None
        for st in stores:
            w, b = folded[st]
            wi.append(torch.clamp(round_half_away(w.detach() / sw.view(-1, 1, 1, 1)), -127, 127))
            bq = torch.from_numpy(qsim.quantize_bias(b.detach().numpy(), s_in, sw.numpy())
                                  .astype(np.int64))
            bi = bq if bi is None else bi + bq
        acc = integer_conv2d(self.ints(xp, c["input"]), torch.cat(wi, 1), stride, pad) + \
            bi.view(1, -1, 1, 1)
        sl = slopes.detach().numpy() if slopes is not None else None
        rq = qsim.conv_requant_params(s_in, sw.numpy(), self.acts[out][0], sl)
        rq = torch.from_numpy(rq.astype(np.int64)).view(4, 1, -1, 1, 1)
        mult, shift = rq[0], rq[1]
        if act == "prelu":
            neg = acc < 0
            mult, shift = torch.where(neg, rq[2], mult), torch.where(neg, rq[3], shift)
        prod = acc * mult
        half = torch.bitwise_left_shift(torch.ones_like(shift), shift - 1)
        r = torch.bitwise_right_shift(prod + half - (prod < 0).to(torch.int64), shift)
        s, z = self.acts[out]
        qmin = max(-128, z) if act == "relu" else -128
        q = torch.clamp(r + z, qmin, 127)
        o = ((q - z).double() * s).float()
        yc = torch.clamp(y, s * (qmin - z), s * (127 - z))
        return yc + (o - yc).detach()

    def circ(self, p: str, x, k: int, act: str, out: str = ""):
        return self.conv(p + ".Conv", x, out or p, k, circular=True, act=act)

    def wconv(self, p: str, x, act: str = "prelu"):
        x = self.circ(p + ".layer1.0", x, 1, act)
        x = self.circ(p + ".layer1.2", x, 3, act)
        return self.circ(p + ".layer1.4", x, 1, act)

    # -- the integer operators without weights ------------------------------------------
    # Their arithmetic is reproduced exactly, in int64 (float64 only where every value is an
    # integer below 2^53): their real factors are often simple ratios of scales, so float32
    # rounding would put values on the wrong side of exact ties systematically.
    def ints(self, x, name: str) -> torch.Tensor:
        """q - z of a fake-quantised tensor (its values are exact multiples of its scale)."""
        return round_half_away(x.detach().double() / self.acts[name][0]).to(torch.int64)

    def requant(self, p: torch.Tensor, rshift: int, name: str, y, relu: bool = False):
        """The int8 value clamp(round(p / 2^rshift) + z), dequantised, with the float y's
        straight-through gradient."""
        s, z = self.acts[name]
        qmin = max(-128, z) if relu else -128
        q = torch.clamp(rounding_rshift(p, rshift) + z, qmin, 127)
        out = ((q - z).double() * s).float()
        yc = torch.clamp(y, s * (qmin - z), s * (127 - z))
        return yc + (out - yc).detach()

    def add(self, a, an: str, b, bn: str, alpha, out: str, relu: bool = False):
        """s8_add: out = clamp(z + round((a - za) ma + (b - zb) mb, rshift))."""
        y = a + alpha * b
        if relu:
            y = F.relu(y)
        if not self.enabled:
            return y
        s_out = np.float64(self.acts[out][0])
        al = float(np.float32(float(alpha)))
        ma, mb, sh = qsim.add_multipliers(np.float64(self.acts[an][0]) / s_out,
                                          al * np.float64(self.acts[bn][0]) / s_out)
        return self.requant(self.ints(a, an) * ma + self.ints(b, bn) * mb, sh, out, y, relu)

    def prelu_add(self, a, an: str, slopes, b, bn: str, out: str):
        """s8_prelu_add: PReLU(a) + b in one rounding, the slope in a per-channel multiplier."""
        y = F.prelu(a, slopes) + b
        if not self.enabled:
            return y
        s_out = np.float64(self.acts[out][0])
        pos = np.float64(self.acts[an][0]) / s_out
        rb = np.float64(self.acts[bn][0]) / s_out
        sl = slopes.detach().double().numpy()
        big = pos
        for r in sl * pos:
            if abs(r) > abs(big):
                big = r
        _, mb, sh = qsim.add_multipliers(big, rb)
        ma = on_shift(pos, sh)
        mneg = torch.tensor([on_shift(r, sh) for r in sl * pos], dtype=torch.int64)
        ia = self.ints(a, an)
        mult = torch.where(ia < 0, mneg.view(1, -1, 1, 1), torch.tensor(ma, dtype=torch.int64))
        return self.requant(ia * mult + self.ints(b, bn) * mb, sh, out, y)

    def _taps(self, n_in: int, n_out: int, align: bool, factor: float):
        key = (n_in, n_out, align, factor)
        if key not in self._resize_cache:
            self._resize_cache[key] = resize_taps(n_in, n_out, align, factor)
        return self._resize_cache[key]

    def _resize_acc(self, x, name: str, h: int, w: int, align: bool, factor: float = 0.0):
        """(int64 accumulator sum wy wx (q - z), float32 resize of x with the same weights)."""
        ty = self._taps(x.shape[-2], h, align, factor)
        tx = self._taps(x.shape[-1], w, align, factor)
        if align:
            y = two_tap(two_tap(x, ty, -2, 1.0 / RESIZE_ONE), tx, -1, 1.0 / RESIZE_ONE)
        else:
            # The 2x and 0.5x half-pixel weights (1/4, 3/4, 1/2) are exact in Q11: torch's
            # resize computes the same values, faster.
            y = F.interpolate(x, scale_factor=factor, mode="bilinear", align_corners=False)
        if not self.enabled:
            return None, y
        # Integer taps on integer values: every partial sum is an integer below 2^30, exact
        # in float64.
        acc = two_tap(two_tap(self.ints(x, name).double(), ty, -2), tx, -1)
        return acc.to(torch.int64), y

    def resize(self, x, name: str, factor: float, out: str):
        """s8_resize_bilinear, half-pixel: Q11 taps, one requantisation by s_in / s_out / 2^22."""
        h, w = int(x.shape[-2] * factor), int(x.shape[-1] * factor)
        acc, y = self._resize_acc(x, name, h, w, False, factor)
        if not self.enabled:
            return y
        m, sh = qsim.conv_multiplier(np.float64(self.acts[name][0]) /
                                     np.float64(self.acts[out][0]) / 2.0 ** 22)
        return self.requant(acc * m, sh, out, y)

    def resize_sum(self, xs, names, alphas, h: int, w: int, out: str):
        """s8_resize_sum: sum_i alpha_i upAC(x_i), one common shift, one rounding."""
        accs, y = [], None
        for x, n, a in zip(xs, names, alphas):
            acc, yi = self._resize_acc(x, n, h, w, True)
            accs.append(acc)
            y = yi if y is None else y + a * yi
        if not self.enabled:
            return y
        s_out = np.float64(self.acts[out][0])
        real = [float(np.float32(float(a))) * np.float64(self.acts[n][0]) / s_out / 2.0 ** 22
                for n, a in zip(names, alphas)]
        sh = 28 - math.frexp(max(abs(r) for r in real))[1]
        total = sum(acc * on_shift(r, sh) for acc, r in zip(accs, real))
        return self.requant(total, sh, out, y)

    # -- the network ----------------------------------------------------------------------
    def resnet_block(self, p: str, x, xn: str, stride: int):
        identity, idn = x, xn
        if p + ".downsample.0" in self.convs:
            identity = self.conv(p + ".downsample.0", x, p + ".downsample", 1, stride)
            idn = p + ".downsample"
        a = self.conv(p + ".conv1", x, p + ".conv1", 3, stride, act="relu")
        last = self.conv(p + ".conv2", a, p + ".conv2", 3)
        return self.add(last, p + ".conv2", identity, idn, 1.0, p, relu=True)

    def backbone(self, x):
        """(x1..x4, their engine names)."""
        p = "feature_extractor.encoder."
        enc = self.model.feature_extractor.encoder
        if p + "layer1.0.conv3" in self.convs:
            raise ValueError("bottleneck ResNets are not simulated")
        x = self.conv(p + "conv1", x, p + "conv1", 7, 2, act="relu")
        x = F.max_pool2d(x, 3, 2, 1)  # on int8 values: exact, keeps the input's parameters
        name = p + "conv1"
        feats, names = [], []
        for s in range(1, 5):
            for b in range(len(getattr(enc, "layer%d" % s))):
                blk = "%slayer%d.%d" % (p, s, b)
                x = self.resnet_block(blk, x, name, 2 if s > 1 and b == 0 else 1)
                name = blk
            feats.append(x)
            names.append(name)
        return feats, names

    def fourier_block(self, name: str, x, xn: str):
        f = name + ".block.0"
        s = f + ".conv_gg"
        h = x.shape[1] // 2
        loc, glo = x[:, :h], x[:, h:]
        (wll, bll), (wgl, bgl) = self.weights([f + ".conv_ll", f + ".conv_gl"])
        lg1 = self._conv(x, torch.cat([wll, wgl], 1), bll + bgl, [f + ".conv_ll", f + ".conv_gl"],
                         f + ".conv_ll+gl", 3, 1, False, "prelu")
        out_loc = self.add(lg1, f + ".conv_ll+gl", loc, xn, 1.0, f)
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
        pre = self.add(lg, f + ".conv_lg", oc, s + ".outConv", 1.0, f + ".bnaf2")
        out_glo = self.prelu_add(pre, f + ".bnaf2", self.t(f + ".bnaf2.1.weight"), glo, xn, f)
        return torch.cat([out_loc, out_glo], 1)

    def up_aligned(self, x, h: int, w: int):
        """The fp32 align-corners resize (the float depth head's, torch's rule)."""
        if x.shape[-2:] == (h, w):
            return x
        return F.interpolate(x, size=(h, w), mode="bilinear", align_corners=True)

    def head_sum(self, p: str, feats, act: str, h: int, w: int, quantised: bool):
        head = self.model.get_submodule(p)
        ms, names, alphas = [], [], []
        for i, x in enumerate(feats):
            n = "%s.ScaleMediator.%d.0" % (p, i)
            ms.append(self.wconv(n, x, act))
            names.append(n + ".layer1.4")
            alphas.append(head.alphas[i] if i else 1.0)
        if quantised:
            return self.resize_sum(ms, names, alphas, h, w, p + ".sum")
        # The fp32 resize-sum of the float depth head (exact float fractions).
        total = None
        for m, a in zip(ms, alphas):
            u = self.up_aligned(m, h, w)
            total = u if total is None else total + a * u
        return total

    def forward(self, rgb: torch.Tensor):
        """rgb [N,3,H,W] in [0,1] -> (depth [N,1,H,W], logits [N,C,H,W]) as the engine gives
        them (logits dequantised from int8)."""
        m = self.model
        h, w = rgb.shape[-2:]
        x = self.fq((rgb - m._mean) / m._std, "input")
        xs, xn = self.backbone(x)
        f = [self.fourier_block("Encoder.FB1", xs[0], xn[0])]
        fn = ["Encoder.FB1.block.0"]
        for i in range(1, 4):
            n = str(i)
            dn = self.resize(f[-1], fn[-1], 0.5, "Encoder.down" + n)
            c = self.wconv("Encoder.convB" + n, dn)
            t = self.add(c, "Encoder.convB%s.layer1.4" % n, xs[i], xn[i], 1.0,
                         "Encoder.convB%s.add" % n)
            f.append(self.fourier_block("Encoder.FB%d" % (i + 1), t, "Encoder.convB%s.add" % n))
            fn.append("Encoder.FB%d.block.0" % (i + 1))
        z = self.wconv("Encoder.convB4", f[3])
        dec = m.Decoder
        c = self.wconv("Decoder.convB4", z)
        t = self.add(c, "Decoder.convB4.layer1.4", f[3], fn[3], dec.alpha4, "Decoder.convB4.add")
        d = [self.fourier_block("Decoder.FB4", t, "Decoder.convB4.add")]
        dn_ = ["Decoder.FB4.block.0"]
        for k in (3, 2, 1):
            n = str(k)
            u = self.wconv("Decoder.convB" + n, d[-1])
            upx = self.resize(u, "Decoder.convB%s.layer1.4" % n, 2.0, "Decoder.up%s.resize" % n)
            t = self.add(upx, "Decoder.up%s.resize" % n, f[k - 1], fn[k - 1],
                         getattr(dec, "alpha" + n), "Decoder.up" + n)
            d.append(self.fourier_block("Decoder.FB" + n, t, "Decoder.up" + n))
            dn_.append("Decoder.FB%s.block.0" % n)
        for uidx in (1, 2):
            p = "Decoder.U%d" % uidx
            c = self.wconv(p + ".0", d[-1])
            upx = self.resize(c, p + ".0.layer1.4", 2.0, p + ".up")
            d.append(self.fourier_block(p + ".2", upx, p + ".up"))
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
            depth = self._conv(dsum, wd, bd, [p + ".outDepthConv.Conv"], "", 3, 1, True, "relu",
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
