// SPDX-License-Identifier: Apache-2.0
// The engine's state, shared by its three parts: engine.cpp (creation and the run loop),
// op_kernels.cpp (what each operator runs, chosen once per operator) and the calibration
// observer. Internal to src/nn.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "fft/rfft2.hpp"
#include "kernels/f32_pointwise.hpp"
#include "kernels/s8_pointwise.hpp"
#include "nn/calibration.hpp"
#include "nn/calibration_observer.hpp"
#include "nn/conv_runner.hpp"
#include "nn/fredsnet_builder.hpp"
#include "nn/graph.hpp"
#include "nn/memory_planner.hpp"
#include "panonav/engine.hpp"

namespace panonav {

// Channels per FFT task: the FFT scratch is sized for it (engine.cpp) and the FFT operators
// are split by it (op_kernels.cpp).
constexpr int kFftChannelsPerTask = 8;

// The fp32 pointwise kernels as one table, like the int8 ones (kernels::S8PointwiseKernels),
// bound once for the chosen ISA; only the resize-sum has vector variants so far.
struct F32PointwiseKernels {
  decltype(&kernels::f32_normalize_rgb__scalar) normalize = nullptr;
  decltype(&kernels::f32_maxpool3x3s2p1__scalar) maxpool = nullptr;
  decltype(&kernels::f32_resize_bilinear__scalar) resize = nullptr;
  decltype(&kernels::f32_add__scalar) add = nullptr;
  decltype(&kernels::f32_argmax_u8__scalar) argmax = nullptr;
  kernels::F32ResizeSumFn resize_sum = nullptr;
};

// The input of one run(), which only the normalize operator reads.
struct FrameInput {
  const float* rgb = nullptr;
  std::size_t row_stride = 0;
};

// One operator's execution: bound once at creation to its kind and operand precision
// (nn::bind_op_fns), so run() neither switches on the kind nor tests precisions.
using OpFn = void (*)(nn::EngineState& m, const nn::Op& op, const FrameInput& in);

struct nn::EngineState {
  FredsnetConfig config;
  EngineOptions options;
  nn::Graph graph;
  std::vector<OpFn> op_fns;  // per op of graph.ops
  nn::MemoryPlan plan;
  AlignedBuffer owned_arena;
  std::byte* arena = nullptr;
  AlignedBuffer fft_storage;
  std::vector<fft::Rfft2Plan> fft_plans;
  std::vector<nn::ConvRunner> convs;
  std::vector<nn::S8ConvRunner> s8convs;
  nn::GraphMode mode = nn::GraphMode::kFp32;
  // The pointwise kernels of the chosen ISA, looked up once.
  const kernels::S8PointwiseKernels* s8pw = nullptr;
  F32PointwiseKernels f32pw;
  std::unique_ptr<nn::CalibrationObserver> calibration;  // calibration graphs only
  std::unique_ptr<ThreadPool> pool;
  std::vector<LayerProfile> profile;
  std::size_t weight_bytes = 0;
  kernels::Isa isa = kernels::Isa::kScalar;

  const nn::TensorDesc& desc(nn::TensorRef r) const {
    return graph.tensors[static_cast<std::size_t>(r.tensor)];
  }
  bool is_s8(nn::TensorRef r) const { return desc(r).type == nn::DataType::kS8; }
  std::byte* data(int tensor) const {
    return arena + graph.tensors[static_cast<std::size_t>(tensor)].offset;
  }

  // A channel slice of an arena tensor as a kernel view (F32View or S8View).
  template <typename View>
  View view_as(nn::TensorRef r) const {
    const nn::TensorDesc& d = desc(r);
    View v;
    v.data = reinterpret_cast<decltype(v.data)>(data(r.tensor)) + r.c_offset;
    v.h = d.h;
    v.w = d.w;
    v.c = r.c;
    v.pixel_stride = static_cast<std::size_t>(d.c);
    return v;
  }
  kernels::F32View view(nn::TensorRef r) const { return view_as<kernels::F32View>(r); }
  kernels::S8View s8view(nn::TensorRef r) const { return view_as<kernels::S8View>(r); }

  // A convolution's bound arguments (Conv2dArgs or S8Conv2dArgs).
  template <typename Args>
  Args conv_args(const nn::Op& op) const {
    Args args;
    if constexpr (std::is_same_v<Args, kernels::Conv2dArgs>) {
      const kernels::F32View in = view(op.in), out = view(op.out);
      args.in = in.data;
      args.in_pixel_stride = in.pixel_stride;
      args.out = out.data;
      args.out_pixel_stride = out.pixel_stride;
      const nn::ConvOpParams& p = op.as<nn::ConvOpParams>();
      args.accumulate = p.accumulate;
      if (p.residual.valid()) {
        const kernels::F32View r = view(p.residual);
        args.residual = r.data;
        args.residual_pixel_stride = r.pixel_stride;
        args.residual_scale = p.residual_scale;
      }
    } else {
      const kernels::S8View in = s8view(op.in), out = s8view(op.out);
      args.in = in.data;
      args.in_pixel_stride = in.pixel_stride;
      args.out = out.data;
      args.out_pixel_stride = out.pixel_stride;
    }
    return args;
  }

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
};

namespace nn {

// Chooses every operator's OpFn from the (kind, precision) table, once.
Status bind_op_fns(nn::EngineState& m);

}  // namespace nn
}  // namespace panonav
