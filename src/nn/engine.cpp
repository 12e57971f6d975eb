// SPDX-License-Identifier: Apache-2.0
#include "panonav/engine.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <utility>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "fft/rfft2.hpp"
#include "kernels/s8_pointwise.hpp"
#include "nn/conv_runner.hpp"
#include "nn/fredsnet_builder.hpp"
#include "nn/graph.hpp"
#include "nn/memory_planner.hpp"

namespace panonav {

using nn::Graph;
using nn::Op;
using nn::OpKind;

namespace {

constexpr int kFftChannelsPerTask = 8;

// Adds per-worker scratch tensors and computes every tensor's lifetime.
void finish_graph(Graph& g, int threads) {
  for (std::size_t i = 0; i < g.ops.size(); ++i) {
    Op& op = g.ops[i];
    if (op.kind != OpKind::kFftForward && op.kind != OpKind::kFftInverse) continue;
    const auto [h, w] = g.fft_shapes[static_cast<std::size_t>(op.fft_plan)];
    op.scratch_per_worker = align_up(fft::Rfft2Plan::scratch_bytes(h, w, kFftChannelsPerTask));
    nn::TensorDesc d;
    d.name = op.name + ".scratch";
    d.type = nn::DataType::kBytes;
    d.bytes = op.scratch_per_worker * static_cast<std::size_t>(threads);
    g.tensors.push_back(d);
    op.scratch = static_cast<int>(g.tensors.size() - 1);
  }
  const int last = static_cast<int>(g.ops.size()) - 1;
  for (int i = 0; i <= last; ++i) {
    const Op& op = g.ops[static_cast<std::size_t>(i)];
    std::vector<int> used = {op.in.tensor, op.in2.tensor, op.out.tensor, op.residual.tensor,
                             op.scratch};
    for (const nn::TensorRef& r : op.inputs) used.push_back(r.tensor);
    for (int t : used) {
      if (t < 0) continue;
      nn::TensorDesc& d = g.tensors[static_cast<std::size_t>(t)];
      if (d.first_op < 0) d.first_op = i;
      d.last_op = std::max(d.last_op, i);
    }
  }
  for (auto& d : g.tensors) {
    if (d.keep_to_end) d.last_op = last;
  }
}

nn::MemoryPlan plan_graph(Graph& g) {
  std::vector<nn::PlannedBuffer> bufs(g.tensors.size());
  for (std::size_t i = 0; i < bufs.size(); ++i) {
    bufs[i].bytes = g.tensors[i].bytes;
    bufs[i].first_op = std::max(0, g.tensors[i].first_op);
    bufs[i].last_op = std::max(0, g.tensors[i].last_op);
  }
  nn::MemoryPlan plan = nn::plan_memory(bufs);
  for (std::size_t i = 0; i < bufs.size(); ++i) g.tensors[i].offset = bufs[i].offset;
  return plan;
}

std::size_t fft_bytes(const Graph& g) {
  std::size_t total = 0;
  for (auto [h, w] : g.fft_shapes) total += align_up(fft::Rfft2Plan::persistent_bytes(h, w));
  return total;
}

}  // namespace

struct Engine::Impl {
  FredsnetConfig config;
  EngineOptions options;
  Graph graph;
  nn::MemoryPlan plan;
  AlignedBuffer owned_arena;
  std::byte* arena = nullptr;
  AlignedBuffer fft_storage;
  std::vector<fft::Rfft2Plan> fft_plans;
  std::vector<nn::ConvRunner> convs;
  std::vector<nn::S8ConvRunner> s8convs;
  nn::GraphMode mode = nn::GraphMode::kFp32;
  const kernels::S8PointwiseKernels* s8pw = nullptr;
  // Calibration: per tensor, this frame's and all frames' ranges; per op, whether its output
  // is observed (a later op rewriting the same channels supersedes it).
  std::vector<float> frame_min, frame_max;
  std::vector<std::array<float, 4>> frame_q;  // p999 lo/hi, p9999 lo/hi of this frame
  std::vector<float> values;                  // calibration scratch
  std::vector<ActivationRange> ranges;        // one per quantised tensor
  std::vector<int> range_of;                  // tensor -> index into ranges, -1
  std::vector<bool> observe;                  // per op
  std::vector<QuantisedConv> quant_convs;
  std::unique_ptr<ThreadPool> pool;
  std::vector<LayerProfile> profile;
  std::size_t weight_bytes = 0;
  kernels::Isa isa = kernels::Isa::kScalar;

  kernels::F32View view(nn::TensorRef r) const {
    const nn::TensorDesc& d = graph.tensors[static_cast<std::size_t>(r.tensor)];
    kernels::F32View v;
    v.data = reinterpret_cast<float*>(arena + d.offset) + r.c_offset;
    v.h = d.h;
    v.w = d.w;
    v.c = r.c;
    v.pixel_stride = static_cast<std::size_t>(d.c);
    return v;
  }

  kernels::S8View s8view(nn::TensorRef r) const {
    const nn::TensorDesc& d = graph.tensors[static_cast<std::size_t>(r.tensor)];
    kernels::S8View v;
    v.data = reinterpret_cast<std::int8_t*>(arena + d.offset) + r.c_offset;
    v.h = d.h;
    v.w = d.w;
    v.c = r.c;
    v.pixel_stride = static_cast<std::size_t>(d.c);
    return v;
  }
  const nn::TensorDesc& desc(nn::TensorRef r) const {
    return graph.tensors[static_cast<std::size_t>(r.tensor)];
  }
  bool is_s8(nn::TensorRef r) const { return desc(r).type == nn::DataType::kS8; }

  kernels::S8Conv2dArgs s8_conv_args(const Op& op) const {
    kernels::S8Conv2dArgs args;
    const kernels::S8View in = s8view(op.in), out = s8view(op.out);
    args.in = in.data;
    args.in_pixel_stride = in.pixel_stride;
    args.out = out.data;
    args.out_pixel_stride = out.pixel_stride;
    return args;
  }

  void run_s8_op(const Op& op, const float* rgb, std::size_t row_stride);
  void run_decomposed_f32_op(const Op& op);
  void record(const Op& op);

  // Splits `rows` into about 4 tasks per thread so uneven rows still balance.
  template <typename F>
  void for_rows(int rows, F&& f) {
    const int tasks = std::min(rows, pool->threads() * 4);
    pool->run(tasks, [&](int t, int) {
      const int b = static_cast<int>(static_cast<long long>(rows) * t / tasks);
      const int e = static_cast<int>(static_cast<long long>(rows) * (t + 1) / tasks);
      f(b, e);
    });
  }

  kernels::Conv2dArgs conv_args(const Op& op) const {
    kernels::Conv2dArgs args;
    const kernels::F32View in = view(op.in), out = view(op.out);
    args.in = in.data;
    args.in_pixel_stride = in.pixel_stride;
    args.out = out.data;
    args.out_pixel_stride = out.pixel_stride;
    args.accumulate = op.accumulate;
    if (op.residual.valid()) {
      const kernels::F32View r = view(op.residual);
      args.residual = r.data;
      args.residual_pixel_stride = r.pixel_stride;
      args.residual_scale = op.residual_scale;
    }
    return args;
  }

  void run_op(const Op& op, const float* rgb, std::size_t row_stride);
};

void Engine::Impl::run_s8_op(const Op& op, const float* rgb, std::size_t row_stride) {
  switch (op.kind) {
    case OpKind::kNormalize: {
      const kernels::S8View out = s8view(op.out);
      const nn::TensorDesc& d = desc(op.out);
      for_rows(out.h, [&](int b, int e) {
        s8pw->normalize(rgb, row_stride, config.mean.data(), config.std.data(), d.scale,
                        d.zero_point, out, b, e);
      });
      break;
    }
    case OpKind::kS8Conv:
      s8convs[static_cast<std::size_t>(op.conv)].run(s8_conv_args(op), *pool);
      break;
    case OpKind::kMaxPool: {
      const kernels::S8View in = s8view(op.in), out = s8view(op.out);
      for_rows(out.h, [&](int b, int e) { s8pw->maxpool(in, out, b, e); });
      break;
    }
    case OpKind::kResize: {
      const kernels::S8View in = s8view(op.in), out = s8view(op.out);
      const kernels::S8ResizeTap* xt = op.taps.data();
      const kernels::S8ResizeTap* yt = xt + out.w;
      for_rows(out.h, [&](int b, int e) { s8pw->resize(in, out, op.s8resize, xt, yt, b, e); });
      break;
    }
    case OpKind::kAdd: {
      const kernels::S8View a = s8view(op.in), b2 = s8view(op.in2), out = s8view(op.out);
      for_rows(out.h, [&](int b, int e) { s8pw->add(a, b2, out, op.s8add, b, e); });
      break;
    }
    case OpKind::kPreluAdd: {
      const kernels::S8View a = s8view(op.in), b2 = s8view(op.in2), out = s8view(op.out);
      kernels::S8PreluAddParams p = op.s8prelu;
      p.a_neg_multiplier = op.s8_neg.data();
      for_rows(out.h, [&](int b, int e) { s8pw->prelu_add(a, b2, out, p, b, e); });
      break;
    }
    case OpKind::kResizeSum: {
      kernels::S8View ins[kernels::kS8ResizeSumMaxInputs];
      for (std::size_t i = 0; i < op.inputs.size(); ++i) ins[i] = s8view(op.inputs[i]);
      const kernels::S8View out = s8view(op.out);
      const kernels::S8ResizeTap* xt[kernels::kS8ResizeSumMaxInputs];
      const kernels::S8ResizeTap* yt[kernels::kS8ResizeSumMaxInputs];
      for (std::size_t i = 0; i < op.inputs.size(); ++i) {
        xt[i] = op.taps.data() + i * static_cast<std::size_t>(out.w + out.h);
        yt[i] = xt[i] + out.w;
      }
      for_rows(out.h, [&](int b, int e) { s8pw->resize_sum(ins, out, op.s8rsum, xt, yt, b, e); });
      break;
    }
    case OpKind::kQuantize: {
      const kernels::F32View in = view(op.in);
      const kernels::S8View out = s8view(op.out);
      const nn::TensorDesc& d = desc(op.out);
      for_rows(out.h, [&](int b, int e) { s8pw->quantize(in, d.scale, d.zero_point, out, b, e); });
      break;
    }
    case OpKind::kDequantize: {
      const kernels::S8View in = s8view(op.in);
      const kernels::F32View out = view(op.out);
      const nn::TensorDesc& d = desc(op.in);
      for_rows(out.h,
               [&](int b, int e) { s8pw->dequantize(in, d.scale, d.zero_point, out, b, e); });
      break;
    }
    case OpKind::kArgmax: {
      const kernels::S8View in = s8view(op.in);
      auto* labels = reinterpret_cast<std::uint8_t*>(arena + desc(op.out).offset);
      for_rows(in.h, [&](int b, int e) { s8pw->argmax(in, labels, b, e); });
      break;
    }
    default:
      break;  // not reached: the other kinds have fp32 operands
  }
}

// The calibration graph's fp32 forms of the decomposed operators.
void Engine::Impl::run_decomposed_f32_op(const Op& op) {
  const kernels::F32View a = view(op.in), b2 = view(op.in2), out = view(op.out);
  if (op.kind == OpKind::kAdd) {
    const float alpha = op.alpha;
    const bool relu = op.relu;
    for_rows(out.h, [&](int b, int e) {
      for (int y = b; y < e; ++y) {
        for (int x = 0; x < out.w; ++x) {
          const float* pa = a.at(y, x);
          const float* pb = b2.at(y, x);
          float* po = out.at(y, x);
          for (int c = 0; c < out.c; ++c) {
            const float v = pa[c] + alpha * pb[c];
            po[c] = relu && v < 0.0f ? 0.0f : v;
          }
        }
      }
    });
  } else {  // kPreluAdd
    const float* slopes = op.slopes.data();
    for_rows(out.h, [&](int b, int e) {
      for (int y = b; y < e; ++y) {
        for (int x = 0; x < out.w; ++x) {
          const float* pa = a.at(y, x);
          const float* pb = b2.at(y, x);
          float* po = out.at(y, x);
          for (int c = 0; c < out.c; ++c) {
            const float v = pa[c] < 0.0f ? slopes[c] * pa[c] : pa[c];
            po[c] = v + pb[c];
          }
        }
      }
    });
  }
}

void Engine::Impl::record(const Op& op) {
  const int t = op.out.tensor;
  const int r = range_of[static_cast<std::size_t>(t)];
  if (r < 0) return;
  const kernels::F32View v = view(op.out);
  const auto ri = static_cast<std::size_t>(r);
  float lo = frame_min[ri], hi = frame_max[ri];
  values.clear();
  for (int y = 0; y < v.h; ++y) {
    for (int x = 0; x < v.w; ++x) {
      const float* p = v.at(y, x);
      for (int c = 0; c < v.c; ++c) {
        lo = std::min(lo, p[c]);
        hi = std::max(hi, p[c]);
        values.push_back(p[c]);
      }
    }
  }
  frame_min[ri] = lo;
  frame_max[ri] = hi;
  // Quantiles by selection; a tensor written in channel slices by several operators keeps the
  // widest of its slices' quantiles.
  const double tails[2] = {1e-3, 1e-4};
  for (int k = 0; k < 2; ++k) {
    const auto n = values.size();
    const auto i_lo = static_cast<std::size_t>(tails[k] * static_cast<double>(n - 1));
    const auto i_hi = n - 1 - i_lo;
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i_lo),
                     values.end());
    const float qlo = values[i_lo];
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i_hi),
                     values.end());
    const float qhi = values[i_hi];
    frame_q[ri][2 * k] = std::min(frame_q[ri][2 * k], qlo);
    frame_q[ri][2 * k + 1] = std::max(frame_q[ri][2 * k + 1], qhi);
  }
}

void Engine::Impl::run_op(const Op& op, const float* rgb, std::size_t row_stride) {
  if (mode == nn::GraphMode::kInt8 && op.out.valid() &&
      (is_s8(op.out) || (op.in.valid() && is_s8(op.in)))) {
    run_s8_op(op, rgb, row_stride);
    return;
  }
  if (op.kind == OpKind::kPreluAdd || (op.kind == OpKind::kAdd && (op.alpha != 1.0f || op.relu))) {
    run_decomposed_f32_op(op);
    return;
  }
  if (op.kind == OpKind::kResizeSum) {  // fp32: the fused graph's accumulating resizes
    const kernels::F32View out = view(op.out);
    if (op.inputs.size() > kernels::kF32ResizeSumMaxInputs) {
      for (std::size_t i = 0; i < op.inputs.size(); ++i) {
        const kernels::F32View in = view(op.inputs[i]);
        kernels::ResizeParams p;
        p.mode = kernels::ResizeMode::kAlignCorners;
        p.accumulate = i > 0;
        p.input_scale = op.alphas[i];
        for_rows(out.h,
                 [&](int b, int e) { kernels::f32_resize_bilinear__scalar(in, out, p, b, e); });
      }
      return;
    }
    kernels::F32View ins[kernels::kF32ResizeSumMaxInputs];
    for (std::size_t i = 0; i < op.inputs.size(); ++i) ins[i] = view(op.inputs[i]);
    const int n = static_cast<int>(op.inputs.size());
    // One pass over the output for all inputs (same bits as one accumulating pass each).
    const kernels::F32ResizeSumFn fn =
        kernels::f32_resize_sum_kernel(isa == kernels::Isa::kAvx512).fn;
    for_rows(out.h, [&](int b, int e) { fn(ins, op.alphas.data(), n, out, b, e); });
    return;
  }
  switch (op.kind) {
    case OpKind::kNormalize: {
      const kernels::F32View out = view(op.out);
      for_rows(out.h, [&](int b, int e) {
        kernels::f32_normalize_rgb__scalar(rgb, row_stride, config.mean.data(), config.std.data(),
                                           out, b, e);
      });
      break;
    }
    case OpKind::kConv:
      convs[static_cast<std::size_t>(op.conv)].run(conv_args(op), *pool);
      break;
    case OpKind::kMaxPool: {
      const kernels::F32View in = view(op.in), out = view(op.out);
      for_rows(out.h, [&](int b, int e) { kernels::f32_maxpool3x3s2p1__scalar(in, out, b, e); });
      break;
    }
    case OpKind::kResize: {
      const kernels::F32View in = view(op.in), out = view(op.out);
      kernels::ResizeParams p = op.resize;
      if (op.residual.valid()) {
        const kernels::F32View r = view(op.residual);
        p.residual = r.data;
        p.residual_pixel_stride = r.pixel_stride;
      }
      for_rows(out.h,
               [&](int b, int e) { kernels::f32_resize_bilinear__scalar(in, out, p, b, e); });
      break;
    }
    case OpKind::kAdd: {
      const kernels::F32View a = view(op.in), b2 = view(op.in2), out = view(op.out);
      for_rows(out.h, [&](int b, int e) { kernels::f32_add__scalar(a, b2, out, b, e); });
      break;
    }
    case OpKind::kFftForward:
    case OpKind::kFftInverse: {
      const kernels::F32View in = view(op.in), out = view(op.out);
      const fft::Rfft2Plan& fft_plan = fft_plans[static_cast<std::size_t>(op.fft_plan)];
      std::byte* scratch = arena + graph.tensors[static_cast<std::size_t>(op.scratch)].offset;
      const int channels = in.c;
      const int tasks = (channels + kFftChannelsPerTask - 1) / kFftChannelsPerTask;
      const bool forward = op.kind == OpKind::kFftForward;
      pool->run(tasks, [&](int t, int worker) {
        const int cb = t * kFftChannelsPerTask;
        const int ce = std::min(channels, cb + kFftChannelsPerTask);
        std::span<std::byte> s(scratch + static_cast<std::size_t>(worker) * op.scratch_per_worker,
                               op.scratch_per_worker);
        if (forward) {
          fft_plan.forward(in.data, in.pixel_stride, out.data, out.pixel_stride, cb, ce, s);
        } else {
          fft_plan.inverse(in.data, in.pixel_stride, out.data, out.pixel_stride, cb, ce, s);
        }
      });
      break;
    }
    case OpKind::kArgmax: {
      const kernels::F32View in = view(op.in);
      auto* labels = reinterpret_cast<std::uint8_t*>(
          arena + graph.tensors[static_cast<std::size_t>(op.out.tensor)].offset);
      for_rows(in.h, [&](int b, int e) { kernels::f32_argmax_u8__scalar(in, labels, b, e); });
      break;
    }
    case OpKind::kS8Conv:
    case OpKind::kPreluAdd:
    case OpKind::kQuantize:
    case OpKind::kDequantize:
    case OpKind::kResizeSum:
      break;  // int8 operands: run_s8_op
  }
}

Result<Engine::Plan> Engine::plan(const FredsnetConfig& config, const EngineOptions& options) {
  PANONAV_ASSIGN_OR_RETURN(
      Graph g,
      nn::build_fredsnet(config, nullptr,
                         options.calibrate ? nn::GraphMode::kCalibration : nn::GraphMode::kFp32));
  finish_graph(g, std::max(1, options.threads));
  const nn::MemoryPlan mp = plan_graph(g);
  Plan p;
  p.memory.arena_bytes = mp.arena_bytes;
  p.memory.arena_lower_bound_bytes = mp.lower_bound_bytes;
  p.memory.weight_bytes = fft_bytes(g);
  PANONAV_ASSIGN_OR_RETURN(kernels::Isa isa, nn::choose_isa(options.isa));
  for (const auto& c : g.convs) p.memory.weight_bytes += nn::ConvRunner::packed_bytes(c, isa);
  for (const auto& c : g.s8convs) {
    p.memory.weight_bytes += nn::S8ConvRunner::packed_bytes(c, isa);
  }
  p.macs_per_frame = g.total_macs();
  return p;
}

Result<std::size_t> Engine::arena_bytes(const Model& model, const EngineOptions& options) {
  PANONAV_ASSIGN_OR_RETURN(Plan p, plan(model.config(), options));
  return p.memory.arena_bytes;
}

Result<Engine> Engine::create(const Model& model, const EngineOptions& options,
                              std::span<std::byte> arena) {
  if (options.threads < 1 || options.threads > 256) {
    return invalid_argument("threads must be 1..256, got " + std::to_string(options.threads));
  }
  auto impl = std::make_unique<Impl>();
  impl->config = model.config();
  impl->options = options;
  if (options.calibrate && model.config().is_int8()) {
    return invalid_argument(model.source_name() +
                            ": calibration runs an fp32 model; this one is already int8");
  }
  impl->mode = model.config().is_int8() ? nn::GraphMode::kInt8
               : options.calibrate      ? nn::GraphMode::kCalibration
                                        : nn::GraphMode::kFp32;
  PANONAV_ASSIGN_OR_RETURN(impl->graph, nn::build_fredsnet(model.config(), &model, impl->mode));
  finish_graph(impl->graph, options.threads);
  impl->plan = plan_graph(impl->graph);

  if (!arena.empty()) {
    if (arena.size() < impl->plan.arena_bytes) {
      return resource_exhausted(model.source_name() + ": the caller's arena of " +
                                std::to_string(arena.size()) + " bytes is smaller than the " +
                                std::to_string(impl->plan.arena_bytes) + " this model needs with " +
                                std::to_string(options.threads) + " thread(s)");
    }
    if (reinterpret_cast<std::uintptr_t>(arena.data()) % kAlign != 0) {
      return invalid_argument(model.source_name() + ": the caller's arena must be " +
                              std::to_string(kAlign) + "-byte aligned");
    }
    impl->arena = arena.data();
  } else {
    impl->owned_arena = AlignedBuffer(impl->plan.arena_bytes);
    if (impl->owned_arena.failed()) {
      return resource_exhausted(model.source_name() + ": cannot allocate its activation arena of " +
                                std::to_string(impl->plan.arena_bytes) + " bytes");
    }
    impl->arena = impl->owned_arena.data();
  }

  impl->fft_storage = AlignedBuffer(fft_bytes(impl->graph));
  std::size_t off = 0;
  for (auto [h, w] : impl->graph.fft_shapes) {
    const std::size_t n = align_up(fft::Rfft2Plan::persistent_bytes(h, w));
    fft::Rfft2Plan plan;
    PANONAV_RETURN_IF_ERROR(plan.init(h, w, impl->fft_storage.span().subspan(off, n)));
    impl->fft_plans.push_back(plan);
    off += n;
  }
  impl->weight_bytes = impl->fft_storage.size();

  PANONAV_ASSIGN_OR_RETURN(impl->isa, nn::choose_isa(options.isa));
  impl->convs.reserve(impl->graph.convs.size());
  for (auto& layer : impl->graph.convs) {
    PANONAV_ASSIGN_OR_RETURN(nn::ConvRunner runner,
                             nn::ConvRunner::create(layer, impl->isa, options.threads));
    impl->weight_bytes += runner.weight_bytes();
    impl->convs.push_back(std::move(runner));
  }
  impl->s8pw = &kernels::s8_pointwise_kernels(impl->isa);
  if (impl->mode == nn::GraphMode::kInt8) {
    for (Op& op : impl->graph.ops) {  // resize taps, once
      if (op.kind != OpKind::kResize && op.kind != OpKind::kResizeSum) continue;
      const nn::TensorDesc& o = impl->desc(op.out);
      const std::vector<nn::TensorRef> ins =
          op.kind == OpKind::kResize ? std::vector<nn::TensorRef>{op.in} : op.inputs;
      const kernels::ResizeMode mode =
          op.kind == OpKind::kResize ? op.s8resize.mode : op.s8rsum.mode;
      const float factor =
          op.kind == OpKind::kResize ? op.s8resize.scale_factor : op.s8rsum.scale_factor;
      op.taps.resize(ins.size() * static_cast<std::size_t>(o.w + o.h));
      for (std::size_t i = 0; i < ins.size(); ++i) {
        const nn::TensorDesc& d = impl->desc(ins[i]);
        kernels::S8ResizeTap* t = op.taps.data() + i * static_cast<std::size_t>(o.w + o.h);
        kernels::s8_resize_taps(d.w, o.w, mode, factor, t);
        kernels::s8_resize_taps(d.h, o.h, mode, factor, t + o.w);
      }
    }
  }
  impl->s8convs.reserve(impl->graph.s8convs.size());
  for (auto& layer : impl->graph.s8convs) {
    PANONAV_ASSIGN_OR_RETURN(nn::S8ConvRunner runner,
                             nn::S8ConvRunner::create(layer, impl->isa, options.threads));
    impl->weight_bytes += runner.weight_bytes();
    impl->s8convs.push_back(std::move(runner));
  }
  // Every binding is fixed once the arena is: check each now, never per frame.
  for (const Op& op : impl->graph.ops) {
    if (op.kind == OpKind::kConv) {
      PANONAV_RETURN_IF_ERROR(
          impl->convs[static_cast<std::size_t>(op.conv)].check(impl->conv_args(op)));
    } else if (op.kind == OpKind::kS8Conv) {
      PANONAV_RETURN_IF_ERROR(
          impl->s8convs[static_cast<std::size_t>(op.conv)].check(impl->s8_conv_args(op)));
    }
  }
  if (impl->mode == nn::GraphMode::kCalibration) {
    Graph& g = impl->graph;
    impl->range_of.assign(g.tensors.size(), -1);
    for (std::size_t t = 0; t < g.tensors.size(); ++t) {
      if (!g.tensors[t].quantised) continue;
      impl->range_of[t] = static_cast<int>(impl->ranges.size());
      ActivationRange r;
      r.name = g.tensors[t].name;
      impl->ranges.push_back(r);
    }
    impl->frame_min.assign(impl->ranges.size(), 0.0f);
    impl->frame_max.assign(impl->ranges.size(), 0.0f);
    impl->frame_q.assign(impl->ranges.size(), std::array<float, 4>{});
    impl->observe.assign(g.ops.size(), false);
    for (std::size_t i = 0; i < g.ops.size(); ++i) {
      const nn::TensorRef o = g.ops[i].out;
      if (!o.valid()) continue;
      bool superseded = false;
      for (std::size_t j = i + 1; j < g.ops.size(); ++j) {
        const nn::TensorRef q = g.ops[j].out;
        superseded = superseded || (q.tensor == o.tensor && q.c_offset == o.c_offset && q.c == o.c);
      }
      impl->observe[i] = !superseded;
    }
    for (const nn::QuantConvInfo& q : g.quant_convs) {
      impl->quant_convs.push_back(QuantisedConv{q.store, q.bias, q.bn, q.bn_scale_only, q.input,
                                                q.group, q.output, q.prelu});
    }
  }
  impl->pool = std::make_unique<ThreadPool>(options.threads);
  impl->profile.resize(options.profile ? impl->graph.ops.size() : 0);
  for (std::size_t i = 0; i < impl->profile.size(); ++i) {
    impl->profile[i].name = impl->graph.ops[i].name;
    impl->profile[i].kind = nn::op_kind_name(impl->graph.ops[i].kind);
    impl->profile[i].macs = impl->graph.ops[i].macs;
  }
  return Engine(std::move(impl));
}

Status Engine::run(const float* rgb, std::size_t row_stride, InferenceOutputs* out) {
  if (rgb == nullptr || out == nullptr) return invalid_argument("run: null input or output");
  if (row_stride == 0) row_stride = static_cast<std::size_t>(impl_->config.input_w) * 3;
  if (row_stride < static_cast<std::size_t>(impl_->config.input_w) * 3) {
    return invalid_argument("run: row stride smaller than width * 3");
  }
  Impl& m = *impl_;
  const bool calibrating = m.mode == nn::GraphMode::kCalibration;
  if (calibrating) {
    std::fill(m.frame_min.begin(), m.frame_min.end(), std::numeric_limits<float>::infinity());
    std::fill(m.frame_max.begin(), m.frame_max.end(), -std::numeric_limits<float>::infinity());
    constexpr float kInf = std::numeric_limits<float>::infinity();
    std::fill(m.frame_q.begin(), m.frame_q.end(), std::array<float, 4>{kInf, -kInf, kInf, -kInf});
  }
  for (std::size_t i = 0; i < m.graph.ops.size(); ++i) {
    if (m.options.profile) {
      const auto t0 = std::chrono::steady_clock::now();
      m.run_op(m.graph.ops[i], rgb, row_stride);
      const auto t1 = std::chrono::steady_clock::now();
      m.profile[i].ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    } else {
      m.run_op(m.graph.ops[i], rgb, row_stride);
    }
    if (calibrating && m.observe[i]) m.record(m.graph.ops[i]);
  }
  if (calibrating) {
    for (std::size_t r = 0; r < m.ranges.size(); ++r) {
      ActivationRange& a = m.ranges[r];
      const double lo = m.frame_min[r], hi = m.frame_max[r];
      if (a.frames == 0) {
        a.min = lo;
        a.max = hi;
      }
      a.min = std::min(a.min, lo);
      a.max = std::max(a.max, hi);
      a.mean_min += (lo - a.mean_min) / static_cast<double>(a.frames + 1);
      a.mean_max += (hi - a.mean_max) / static_cast<double>(a.frames + 1);
      const std::array<float, 4>& q = m.frame_q[r];
      const double w = 1.0 / static_cast<double>(a.frames + 1);
      a.p999_lo += (q[0] - a.p999_lo) * w;
      a.p999_hi += (q[1] - a.p999_hi) * w;
      a.p9999_lo += (q[2] - a.p9999_lo) * w;
      a.p9999_hi += (q[3] - a.p9999_hi) * w;
      ++a.frames;
    }
  }
  out->depth = reinterpret_cast<const float*>(
      m.arena + m.graph.tensors[static_cast<std::size_t>(m.graph.depth)].offset);
  out->logits = reinterpret_cast<const float*>(
      m.arena + m.graph.tensors[static_cast<std::size_t>(m.graph.logits)].offset);
  out->labels = reinterpret_cast<const std::uint8_t*>(
      m.arena + m.graph.tensors[static_cast<std::size_t>(m.graph.labels)].offset);
  out->height = m.config.input_h;
  out->width = m.config.input_w;
  out->classes = m.config.num_classes;
  return Status::ok();
}

Engine::Engine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;
Engine::~Engine() = default;

const FredsnetConfig& Engine::config() const {
  return impl_->config;
}
MemoryReport Engine::memory() const {
  return {impl_->plan.arena_bytes, impl_->plan.lower_bound_bytes, impl_->weight_bytes};
}
std::uint64_t Engine::macs_per_frame() const {
  return impl_->graph.total_macs();
}
int Engine::threads() const {
  return impl_->pool->threads();
}
const char* Engine::isa_name() const {
  return kernels::isa_name(impl_->isa);
}
std::span<const LayerProfile> Engine::profile() const {
  return impl_->profile;
}
const char* Engine::precision() const {
  switch (impl_->mode) {
    case nn::GraphMode::kInt8:
      return "int8";
    case nn::GraphMode::kCalibration:
      return "fp32-calibration";
    case nn::GraphMode::kFp32:
      break;
  }
  return "fp32";
}
std::span<const ActivationRange> Engine::activation_ranges() const {
  return impl_->ranges;
}
std::span<const QuantisedConv> Engine::quantised_convs() const {
  return impl_->quant_convs;
}

}  // namespace panonav
