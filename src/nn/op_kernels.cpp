// SPDX-License-Identifier: Apache-2.0
// What each operator runs, per (kind, precision): one table, consulted once per operator when
// the engine is created. An operator is int8 when the int8 graph gives it an int8 operand
// (docs/QUANTISATION.md, "The int8 engine graph"); everything else, the float islands included, is
// fp32. Every kernel partitions the output, never a reduction, so threads do not change bits.
#include <array>
#include <span>

#include "nn/engine_impl.hpp"

namespace panonav::nn {
namespace {

using Impl = nn::EngineState;

// fp32 operators.

void f32_normalize(Impl& m, const Op& op, const FrameInput& in) {
  const kernels::F32View out = m.view(op.out);
  m.for_rows(out.h, [&](int b, int e) {
    m.f32pw.normalize(in.rgb, in.row_stride, m.config.mean.data(), m.config.std.data(), out, b, e);
  });
}

void f32_conv(Impl& m, const Op& op, const FrameInput&) {
  m.convs[static_cast<std::size_t>(op.as<ConvOpParams>().layer)].run(
      m.conv_args<kernels::Conv2dArgs>(op), *m.pool);
}

void f32_maxpool(Impl& m, const Op& op, const FrameInput&) {
  const kernels::F32View in = m.view(op.in), out = m.view(op.out);
  m.for_rows(out.h, [&](int b, int e) { m.f32pw.maxpool(in, out, b, e); });
}

void f32_resize(Impl& m, const Op& op, const FrameInput&) {
  const kernels::F32View in = m.view(op.in), out = m.view(op.out);
  const ResizeOpParams& rp = op.as<ResizeOpParams>();
  kernels::ResizeParams p = rp.f32;
  if (rp.residual.valid()) {
    const kernels::F32View r = m.view(rp.residual);
    p.residual = r.data;
    p.residual_pixel_stride = r.pixel_stride;
  }
  m.for_rows(out.h, [&](int b, int e) { m.f32pw.resize(in, out, p, b, e); });
}

void f32_add(Impl& m, const Op& op, const FrameInput&) {
  const kernels::F32View a = m.view(op.in), b2 = m.view(op.in2), out = m.view(op.out);
  m.for_rows(out.h, [&](int b, int e) { m.f32pw.add(a, b2, out, b, e); });
}

// out = f(a, b) elementwise, for the calibration graph's fp32 forms of the int8 adds.
template <typename F>
void f32_binary(Impl& m, const Op& op, F&& f) {
  const kernels::F32View a = m.view(op.in), b2 = m.view(op.in2), out = m.view(op.out);
  m.for_rows(out.h, [&](int b, int e) {
    for (int y = b; y < e; ++y) {
      for (int x = 0; x < out.w; ++x) {
        const float* pa = a.at(y, x);
        const float* pb = b2.at(y, x);
        float* po = out.at(y, x);
        for (int c = 0; c < out.c; ++c) po[c] = f(c, pa[c], pb[c]);
      }
    }
  });
}

void f32_add_scaled(Impl& m, const Op& op, const FrameInput&) {
  const float alpha = op.as<AddOpParams>().alpha;
  const bool relu = op.as<AddOpParams>().relu;
  f32_binary(m, op, [&](int, float a, float b) {
    const float v = a + alpha * b;
    return relu && v < 0.0f ? 0.0f : v;
  });
}

void f32_prelu_add(Impl& m, const Op& op, const FrameInput&) {
  const float* slopes = op.as<PreluAddOpParams>().slopes.data();
  f32_binary(m, op, [&](int c, float a, float b) { return (a < 0.0f ? slopes[c] * a : a) + b; });
}

void f32_fft(Impl& m, const Op& op, const FrameInput&) {
  const kernels::F32View in = m.view(op.in), out = m.view(op.out);
  const FftOpParams& fp = op.as<FftOpParams>();
  const fft::Rfft2Plan& plan = m.fft_plans[static_cast<std::size_t>(fp.plan)];
  std::byte* scratch = m.data(fp.scratch);
  const std::size_t per_worker = fp.scratch_per_worker;
  const int channels = in.c;
  const int tasks = (channels + kFftChannelsPerTask - 1) / kFftChannelsPerTask;
  const bool forward = op.kind == OpKind::kFftForward;
  m.pool->run(tasks, [&](int t, int worker) {
    const int cb = t * kFftChannelsPerTask;
    const int ce = std::min(channels, cb + kFftChannelsPerTask);
    std::span<std::byte> s(scratch + static_cast<std::size_t>(worker) * per_worker, per_worker);
    if (forward) {
      plan.forward(in.data, in.pixel_stride, out.data, out.pixel_stride, cb, ce, s);
    } else {
      plan.inverse(in.data, in.pixel_stride, out.data, out.pixel_stride, cb, ce, s);
    }
  });
}

void f32_argmax(Impl& m, const Op& op, const FrameInput&) {
  const kernels::F32View in = m.view(op.in);
  auto* labels = reinterpret_cast<std::uint8_t*>(m.data(op.out.tensor));
  m.for_rows(in.h, [&](int b, int e) { m.f32pw.argmax(in, labels, b, e); });
}

// The fused graph's accumulating resizes in one pass over the output for all inputs (the same
// bits as one accumulating pass each).
void f32_resize_sum(Impl& m, const Op& op, const FrameInput&) {
  const ResizeSumOpParams& rs = op.as<ResizeSumOpParams>();
  const kernels::F32View out = m.view(op.out);
  kernels::F32View ins[kernels::kF32ResizeSumMaxInputs];
  for (std::size_t i = 0; i < rs.inputs.size(); ++i) ins[i] = m.view(rs.inputs[i]);
  const int n = static_cast<int>(rs.inputs.size());
  const kernels::F32ResizeSumFn fn = m.f32pw.resize_sum;
  m.for_rows(out.h, [&](int b, int e) { fn(ins, rs.alphas.data(), n, out, b, e); });
}

// More inputs than the one-pass kernel takes: one accumulating resize each.
void f32_resize_sum_passes(Impl& m, const Op& op, const FrameInput&) {
  const ResizeSumOpParams& rs = op.as<ResizeSumOpParams>();
  const kernels::F32View out = m.view(op.out);
  for (std::size_t i = 0; i < rs.inputs.size(); ++i) {
    const kernels::F32View in = m.view(rs.inputs[i]);
    kernels::ResizeParams p;
    p.mode = kernels::ResizeMode::kAlignCorners;
    p.accumulate = i > 0;
    p.input_scale = rs.alphas[i];
    m.for_rows(out.h, [&](int b, int e) { m.f32pw.resize(in, out, p, b, e); });
  }
}

// int8 operators, through the pointwise kernels of the chosen ISA.

void s8_normalize(Impl& m, const Op& op, const FrameInput& in) {
  const kernels::S8View out = m.s8view(op.out);
  const TensorDesc& d = m.desc(op.out);
  m.for_rows(out.h, [&](int b, int e) {
    m.s8pw->normalize(in.rgb, in.row_stride, m.config.mean.data(), m.config.std.data(), d.scale,
                      d.zero_point, out, b, e);
  });
}

void s8_conv(Impl& m, const Op& op, const FrameInput&) {
  m.s8convs[static_cast<std::size_t>(op.as<ConvOpParams>().layer)].run(
      m.conv_args<kernels::S8Conv2dArgs>(op), *m.pool);
}

void s8_maxpool(Impl& m, const Op& op, const FrameInput&) {
  const kernels::S8View in = m.s8view(op.in), out = m.s8view(op.out);
  m.for_rows(out.h, [&](int b, int e) { m.s8pw->maxpool(in, out, b, e); });
}

void s8_resize(Impl& m, const Op& op, const FrameInput&) {
  const kernels::S8View in = m.s8view(op.in), out = m.s8view(op.out);
  const ResizeOpParams& rp = op.as<ResizeOpParams>();
  const kernels::S8ResizeTap* xt = rp.taps.data();
  const kernels::S8ResizeTap* yt = xt + out.w;
  m.for_rows(out.h, [&](int b, int e) { m.s8pw->resize(in, out, rp.s8, xt, yt, b, e); });
}

void s8_add(Impl& m, const Op& op, const FrameInput&) {
  const kernels::S8View a = m.s8view(op.in), b2 = m.s8view(op.in2), out = m.s8view(op.out);
  m.for_rows(out.h, [&](int b, int e) { m.s8pw->add(a, b2, out, op.as<AddOpParams>().s8, b, e); });
}

void s8_prelu_add(Impl& m, const Op& op, const FrameInput&) {
  const kernels::S8View a = m.s8view(op.in), b2 = m.s8view(op.in2), out = m.s8view(op.out);
  const PreluAddOpParams& pp = op.as<PreluAddOpParams>();
  kernels::S8PreluAddParams p = pp.s8;
  p.a_neg_multiplier = pp.s8_neg.data();
  m.for_rows(out.h, [&](int b, int e) { m.s8pw->prelu_add(a, b2, out, p, b, e); });
}

void s8_resize_sum(Impl& m, const Op& op, const FrameInput&) {
  const ResizeSumOpParams& rs = op.as<ResizeSumOpParams>();
  kernels::S8View ins[kernels::kS8ResizeSumMaxInputs];
  for (std::size_t i = 0; i < rs.inputs.size(); ++i) ins[i] = m.s8view(rs.inputs[i]);
  const kernels::S8View out = m.s8view(op.out);
  const kernels::S8ResizeTap* xt[kernels::kS8ResizeSumMaxInputs];
  const kernels::S8ResizeTap* yt[kernels::kS8ResizeSumMaxInputs];
  for (std::size_t i = 0; i < rs.inputs.size(); ++i) {
    xt[i] = rs.taps.data() + i * static_cast<std::size_t>(out.w + out.h);
    yt[i] = xt[i] + out.w;
  }
  m.for_rows(out.h, [&](int b, int e) { m.s8pw->resize_sum(ins, out, rs.s8, xt, yt, b, e); });
}

void s8_quantize(Impl& m, const Op& op, const FrameInput&) {
  const kernels::F32View in = m.view(op.in);
  const kernels::S8View out = m.s8view(op.out);
  const TensorDesc& d = m.desc(op.out);
  m.for_rows(out.h, [&](int b, int e) { m.s8pw->quantize(in, d.scale, d.zero_point, out, b, e); });
}

void s8_dequantize(Impl& m, const Op& op, const FrameInput&) {
  const kernels::S8View in = m.s8view(op.in);
  const kernels::F32View out = m.view(op.out);
  const TensorDesc& d = m.desc(op.in);
  m.for_rows(out.h,
             [&](int b, int e) { m.s8pw->dequantize(in, d.scale, d.zero_point, out, b, e); });
}

void s8_argmax(Impl& m, const Op& op, const FrameInput&) {
  const kernels::S8View in = m.s8view(op.in);
  auto* labels = reinterpret_cast<std::uint8_t*>(m.data(op.out.tensor));
  m.for_rows(in.h, [&](int b, int e) { m.s8pw->argmax(in, labels, b, e); });
}

constexpr std::size_t kKinds = static_cast<std::size_t>(OpKind::kResizeSum) + 1;
struct KernelEntry {
  OpFn f32, s8;  // null: the kind has no operator of that precision
};
// Indexed by OpKind, in its order.
constexpr std::array<KernelEntry, kKinds> kKernels = {{
    {f32_normalize, s8_normalize},    // kNormalize
    {f32_conv, nullptr},              // kConv
    {f32_maxpool, s8_maxpool},        // kMaxPool
    {f32_resize, s8_resize},          // kResize
    {f32_add, s8_add},                // kAdd (f32_add_scaled where alpha or ReLU)
    {f32_fft, nullptr},               // kFftForward
    {f32_fft, nullptr},               // kFftInverse
    {f32_argmax, s8_argmax},          // kArgmax
    {nullptr, s8_conv},               // kS8Conv
    {f32_prelu_add, s8_prelu_add},    // kPreluAdd
    {nullptr, s8_quantize},           // kQuantize
    {nullptr, s8_dequantize},         // kDequantize
    {f32_resize_sum, s8_resize_sum},  // kResizeSum (f32_resize_sum_passes beyond its inputs)
}};

}  // namespace

Status bind_op_fns(nn::EngineState& m) {
  m.f32pw.normalize = kernels::f32_normalize_rgb__scalar;
  m.f32pw.maxpool = kernels::f32_maxpool3x3s2p1__scalar;
  m.f32pw.resize = kernels::f32_resize_bilinear__scalar;
  m.f32pw.add = kernels::f32_add__scalar;
  m.f32pw.argmax = kernels::f32_argmax_u8__scalar;
  m.f32pw.resize_sum = kernels::f32_resize_sum_kernel(m.isa == kernels::Isa::kAvx512).fn;
  m.s8pw = &kernels::s8_pointwise_kernels(m.isa);
  m.op_fns.clear();
  m.op_fns.reserve(m.graph.ops.size());
  for (const Op& op : m.graph.ops) {
    const bool s8 = m.mode == GraphMode::kInt8 && op.out.valid() &&
                    (m.is_s8(op.out) || (op.in.valid() && m.is_s8(op.in)));
    const KernelEntry& k = kKernels[static_cast<std::size_t>(op.kind)];
    OpFn fn = s8 ? k.s8 : k.f32;
    const AddOpParams* add = op.get_if<AddOpParams>();
    if (!s8 && add != nullptr && (add->alpha != 1.0f || add->relu)) fn = f32_add_scaled;
    const ResizeSumOpParams* rs = op.get_if<ResizeSumOpParams>();
    if (!s8 && rs != nullptr && rs->inputs.size() > kernels::kF32ResizeSumMaxInputs) {
      fn = f32_resize_sum_passes;
    }
    if (fn == nullptr) {
      return internal_error(std::string("operator '") + op.name + "' (" + op_kind_name(op.kind) +
                            "): no " + (s8 ? "int8" : "fp32") + " kernel");
    }
    m.op_fns.push_back(fn);
  }
  return Status::ok();
}

}  // namespace panonav::nn
