// SPDX-License-Identifier: Apache-2.0
#include "panonav/engine.hpp"

#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

#include "nn/engine_impl.hpp"

namespace panonav {

using nn::Graph;
using nn::Op;
using nn::OpKind;

namespace {

// Adds per-worker scratch tensors and computes every tensor's lifetime.
void finish_graph(Graph& g, int threads) {
  for (std::size_t i = 0; i < g.ops.size(); ++i) {
    Op& op = g.ops[i];
    if (op.kind != OpKind::kFftForward && op.kind != OpKind::kFftInverse) continue;
    nn::FftOpParams& fp = op.as<nn::FftOpParams>();
    const auto [h, w] = g.fft_shapes[static_cast<std::size_t>(fp.plan)];
    fp.scratch_per_worker = align_up(fft::Rfft2Plan::scratch_bytes(h, w, kFftChannelsPerTask));
    nn::TensorDesc d;
    d.name = op.name + ".scratch";
    d.type = nn::DataType::kBytes;
    d.bytes = fp.scratch_per_worker * static_cast<std::size_t>(threads);
    g.tensors.push_back(d);
    fp.scratch = static_cast<int>(g.tensors.size() - 1);
  }
  const int last = static_cast<int>(g.ops.size()) - 1;
  for (int i = 0; i <= last; ++i) {
    const Op& op = g.ops[static_cast<std::size_t>(i)];
    std::vector<int> used = {op.in.tensor, op.in2.tensor, op.out.tensor};
    if (const auto* c = op.get_if<nn::ConvOpParams>()) used.push_back(c->residual.tensor);
    if (const auto* r = op.get_if<nn::ResizeOpParams>()) used.push_back(r->residual.tensor);
    if (const auto* f = op.get_if<nn::FftOpParams>()) used.push_back(f->scratch);
    if (const auto* rs = op.get_if<nn::ResizeSumOpParams>()) {
      for (const nn::TensorRef& r : rs->inputs) used.push_back(r.tensor);
    }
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

// An int8 resize's source taps per input: out.w x-taps then out.h y-taps.
void resize_taps(const nn::EngineState& m, nn::TensorRef out, std::span<const nn::TensorRef> ins,
                 kernels::ResizeMode mode, float factor, std::vector<kernels::S8ResizeTap>& taps) {
  const nn::TensorDesc& o = m.desc(out);
  taps.resize(ins.size() * static_cast<std::size_t>(o.w + o.h));
  for (std::size_t i = 0; i < ins.size(); ++i) {
    const nn::TensorDesc& d = m.desc(ins[i]);
    kernels::S8ResizeTap* t = taps.data() + i * static_cast<std::size_t>(o.w + o.h);
    kernels::s8_resize_taps(d.w, o.w, mode, factor, t);
    kernels::s8_resize_taps(d.h, o.h, mode, factor, t + o.w);
  }
}

std::size_t fft_bytes(const Graph& g) {
  std::size_t total = 0;
  for (auto [h, w] : g.fft_shapes) total += align_up(fft::Rfft2Plan::persistent_bytes(h, w));
  return total;
}

}  // namespace

Result<Engine::Plan> Engine::plan(const FredsnetConfig& config, const EngineOptions& options) {
  PANONAV_ASSIGN_OR_RETURN(Graph g, nn::build_fredsnet(config, nullptr, nn::GraphMode::kFp32));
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

// The engine's creation, for inference (Engine::create) and for calibration (calibration.hpp).
struct nn::EngineAccess {
  static Result<Engine> create(const Model& model, const EngineOptions& options,
                               std::span<std::byte> arena, bool calibrate);
  static const nn::EngineState& state(const Engine& e) { return *e.impl_; }
};

Result<Engine> Engine::create(const Model& model, const EngineOptions& options,
                              std::span<std::byte> arena) {
  return nn::EngineAccess::create(model, options, arena, false);
}

Result<Engine> nn::create_calibration_engine(const Model& model, const EngineOptions& options) {
  return EngineAccess::create(model, options, {}, true);
}

std::span<const ActivationRange> nn::activation_ranges(const Engine& engine) {
  const EngineState& m = EngineAccess::state(engine);
  if (!m.calibration) return {};
  return m.calibration->ranges();
}

std::span<const QuantisedConv> nn::quantised_convs(const Engine& engine) {
  const EngineState& m = EngineAccess::state(engine);
  if (!m.calibration) return {};
  return m.calibration->quantised_convs();
}

Result<Engine> nn::EngineAccess::create(const Model& model, const EngineOptions& options,
                                        std::span<std::byte> arena, bool calibrate) {
  if (options.threads < 1 || options.threads > 256) {
    return invalid_argument("threads must be 1..256, got " + std::to_string(options.threads));
  }
  auto impl = std::make_unique<nn::EngineState>();
  impl->config = model.config();
  impl->options = options;
  if (calibrate && model.config().is_int8()) {
    return invalid_argument(model.source_name() +
                            ": calibration runs an fp32 model; this one is already int8");
  }
  impl->mode = model.config().is_int8() ? nn::GraphMode::kInt8
               : calibrate              ? nn::GraphMode::kCalibration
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
  if (impl->mode == nn::GraphMode::kInt8) {
    for (Op& op : impl->graph.ops) {  // resize taps, once
      if (auto* r = std::get_if<nn::ResizeOpParams>(&op.params)) {
        resize_taps(*impl, op.out, {&op.in, 1}, r->s8.mode, r->s8.scale_factor, r->taps);
      } else if (auto* rs = std::get_if<nn::ResizeSumOpParams>(&op.params)) {
        resize_taps(*impl, op.out, rs->inputs, rs->s8.mode, rs->s8.scale_factor, rs->taps);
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
          impl->convs[static_cast<std::size_t>(op.as<nn::ConvOpParams>().layer)].check(
              impl->conv_args<kernels::Conv2dArgs>(op)));
    } else if (op.kind == OpKind::kS8Conv) {
      PANONAV_RETURN_IF_ERROR(
          impl->s8convs[static_cast<std::size_t>(op.as<nn::ConvOpParams>().layer)].check(
              impl->conv_args<kernels::S8Conv2dArgs>(op)));
    }
  }
  if (impl->mode == nn::GraphMode::kCalibration) {
    impl->calibration = std::make_unique<nn::CalibrationObserver>(impl->graph);
  }
  PANONAV_RETURN_IF_ERROR(nn::bind_op_fns(*impl));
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
  nn::EngineState& m = *impl_;
  const FrameInput in{rgb, row_stride};
  nn::CalibrationObserver* const observer = m.calibration.get();
  if (observer != nullptr) observer->begin_frame();
  for (std::size_t i = 0; i < m.graph.ops.size(); ++i) {
    const Op& op = m.graph.ops[i];
    if (m.options.profile) {
      const auto t0 = std::chrono::steady_clock::now();
      m.op_fns[i](m, op, in);
      const auto t1 = std::chrono::steady_clock::now();
      m.profile[i].ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    } else {
      m.op_fns[i](m, op, in);
    }
    if (observer != nullptr && op.out.valid()) observer->after_op(i, m.view(op.out));
  }
  if (observer != nullptr) observer->end_frame();
  out->depth = reinterpret_cast<const float*>(m.data(m.graph.depth));
  out->logits = reinterpret_cast<const float*>(m.data(m.graph.logits));
  out->labels = reinterpret_cast<const std::uint8_t*>(m.data(m.graph.labels));
  out->height = m.config.input_h;
  out->width = m.config.input_w;
  out->classes = m.config.num_classes;
  return Status::ok();
}

Engine::Engine(std::unique_ptr<nn::EngineState> state) : impl_(std::move(state)) {}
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
}  // namespace panonav
