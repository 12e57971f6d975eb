// SPDX-License-Identifier: Apache-2.0
#include "nn/conv_runner.hpp"

#include <utility>

namespace panonav::nn {

Result<kernels::Isa> choose_isa(const std::string& name) {
  if (name.empty()) return kernels::selected_isa();
  PANONAV_ASSIGN_OR_RETURN(kernels::Isa isa, kernels::parse_isa(name));
  if (!kernels::isa_usable(isa)) {
    return unsupported(std::string("ISA '") + name + "' is not usable on this CPU or build");
  }
  return isa;
}

std::size_t ConvRunner::packed_bytes(const ConvLayer& layer, kernels::Isa isa) {
  const kernels::F32Conv2dUkernel* k = kernels::f32_conv2d_choose(layer.shape, isa);
  return k == nullptr ? 0 : kernels::f32_conv2d_packed_bytes(layer.shape, *k);
}

Result<ConvRunner> ConvRunner::create(ConvLayer& layer, kernels::Isa isa, int threads) {
  PANONAV_RETURN_IF_ERROR(kernels::f32_conv2d_check_shape(layer.shape));
  const kernels::F32Conv2dUkernel* k = kernels::f32_conv2d_choose(layer.shape, isa);
  if (k == nullptr) {
    return unsupported(std::string("no fp32 convolution kernel for ISA ") + kernels::isa_name(isa));
  }
  ConvRunner r;
  r.packed_storage_ = AlignedBuffer(kernels::f32_conv2d_packed_bytes(layer.shape, *k));
  if (r.packed_storage_.failed()) return resource_exhausted("cannot allocate packed weights");
  PANONAV_RETURN_IF_ERROR(
      kernels::f32_conv2d_pack(layer.params(), *k, r.packed_storage_.span(), &r.packed_));
  r.tasks_ = kernels::f32_conv2d_tasks(r.packed_, threads);
  r.scratch_per_worker_ = align_up(kernels::f32_conv2d_scratch_bytes(r.packed_));
  r.scratch_ = AlignedBuffer(r.scratch_per_worker_ * static_cast<std::size_t>(threads));
  // The packed copy is all the run needs; the reference layout is start-up memory only.
  std::vector<float>().swap(layer.weights);
  std::vector<float>().swap(layer.bias);
  std::vector<float>().swap(layer.slopes);
  return r;
}

Status ConvRunner::check(const kernels::Conv2dArgs& args) const {
  return kernels::f32_conv2d_check_args(packed_, args);
}

void ConvRunner::run(const kernels::Conv2dArgs& args, ThreadPool& pool) const {
  std::byte* scratch = scratch_.data();
  const std::size_t per = scratch_per_worker_;
  pool.run(tasks_.count(), [&](int t, int worker) {
    kernels::f32_conv2d_run(packed_, args, tasks_, t,
                            scratch + static_cast<std::size_t>(worker) * per);
  });
}

std::size_t S8ConvRunner::packed_bytes(const S8ConvLayer& layer, kernels::Isa isa) {
  const kernels::S8Conv2dUkernel* k = kernels::s8_conv2d_choose(layer.shape, isa);
  return kernels::s8_conv2d_packed_bytes(layer.shape, *k);
}

Result<S8ConvRunner> S8ConvRunner::create(S8ConvLayer& layer, kernels::Isa isa, int threads) {
  const kernels::S8Conv2dUkernel* k = kernels::s8_conv2d_choose(layer.shape, isa);
  S8ConvRunner r;
  const std::size_t bytes = kernels::s8_conv2d_packed_bytes(layer.shape, *k);
  if (bytes == 0) return invalid_argument("int8 convolution: invalid shape");
  r.packed_storage_ = AlignedBuffer(bytes);
  if (r.packed_storage_.failed()) return resource_exhausted("cannot allocate packed weights");
  PANONAV_RETURN_IF_ERROR(
      kernels::s8_conv2d_pack(layer.params(), *k, r.packed_storage_.span(), &r.packed_));
  r.tasks_ = kernels::s8_conv2d_tasks(r.packed_, threads);
  r.scratch_per_worker_ = align_up(kernels::s8_conv2d_scratch_bytes(r.packed_));
  r.scratch_ = AlignedBuffer(r.scratch_per_worker_ * static_cast<std::size_t>(threads));
  std::vector<std::int8_t>().swap(layer.weights);
  std::vector<std::int32_t>().swap(layer.bias);
  return r;
}

Status S8ConvRunner::check(const kernels::S8Conv2dArgs& args) const {
  return kernels::s8_conv2d_check_args(packed_, args);
}

void S8ConvRunner::run(const kernels::S8Conv2dArgs& args, ThreadPool& pool) const {
  std::byte* scratch = scratch_.data();
  const std::size_t per = scratch_per_worker_;
  pool.run(tasks_.count(), [&](int t, int worker) {
    kernels::s8_conv2d_run(packed_, args, tasks_, t,
                           scratch + static_cast<std::size_t>(worker) * per);
  });
}

}  // namespace panonav::nn
