// SPDX-License-Identifier: Apache-2.0
#include "nn/conv_runner.hpp"

#include <utility>

namespace panonav::nn {

Result<kernels::Isa> choose_isa(std::optional<Isa> requested) {
  if (!requested) return kernels::selected_isa();
  if (!kernels::isa_usable(*requested)) {
    return unsupported(std::string("ISA '") + isa_name(*requested) +
                       "' is not usable on this CPU or build");
  }
  return *requested;
}

namespace {

// Each family's kernel entry points, found by overload on its layer and packed types.
Status check_shape(const ConvLayer& l) {
  return kernels::f32_conv2d_check_shape(l.shape);
}
Status check_shape(const S8ConvLayer&) {
  return Status::ok();  // s8_conv2d_packed_bytes returns 0 for an invalid shape
}
const kernels::F32Conv2dUkernel* choose(const ConvLayer& l, kernels::Isa isa) {
  return kernels::f32_conv2d_choose(l.shape, isa);
}
const kernels::S8Conv2dUkernel* choose(const S8ConvLayer& l, kernels::Isa isa) {
  return kernels::s8_conv2d_choose(l.shape, isa);
}
std::size_t bytes(const ConvLayer& l, const kernels::F32Conv2dUkernel& k) {
  return kernels::f32_conv2d_packed_bytes(l.shape, k);
}
std::size_t bytes(const S8ConvLayer& l, const kernels::S8Conv2dUkernel& k) {
  return kernels::s8_conv2d_packed_bytes(l.shape, k);
}
Status pack(const ConvLayer& l, const kernels::F32Conv2dUkernel& k, std::span<std::byte> out,
            kernels::PackedConv2d* p) {
  return kernels::f32_conv2d_pack(l.params(), k, out, p);
}
Status pack(const S8ConvLayer& l, const kernels::S8Conv2dUkernel& k, std::span<std::byte> out,
            kernels::PackedS8Conv2d* p) {
  return kernels::s8_conv2d_pack(l.params(), k, out, p);
}
kernels::F32Conv2dTasks tasks(const kernels::PackedConv2d& p, int threads) {
  return kernels::f32_conv2d_tasks(p, threads);
}
kernels::S8Conv2dTasks tasks(const kernels::PackedS8Conv2d& p, int threads) {
  return kernels::s8_conv2d_tasks(p, threads);
}
std::size_t scratch_bytes(const kernels::PackedConv2d& p) {
  return kernels::f32_conv2d_scratch_bytes(p);
}
std::size_t scratch_bytes(const kernels::PackedS8Conv2d& p) {
  return kernels::s8_conv2d_scratch_bytes(p);
}
Status check_args(const kernels::PackedConv2d& p, const kernels::Conv2dArgs& a) {
  return kernels::f32_conv2d_check_args(p, a);
}
Status check_args(const kernels::PackedS8Conv2d& p, const kernels::S8Conv2dArgs& a) {
  return kernels::s8_conv2d_check_args(p, a);
}
void run_task(const kernels::PackedConv2d& p, const kernels::Conv2dArgs& a,
              const kernels::F32Conv2dTasks& t, int task, std::byte* scratch) {
  kernels::f32_conv2d_run(p, a, t, task, scratch);
}
void run_task(const kernels::PackedS8Conv2d& p, const kernels::S8Conv2dArgs& a,
              const kernels::S8Conv2dTasks& t, int task, std::byte* scratch) {
  kernels::s8_conv2d_run(p, a, t, task, scratch);
}
// The packed copy is all the run needs; the reference layout is start-up memory only.
void release(ConvLayer& l) {
  std::vector<float>().swap(l.weights);
  std::vector<float>().swap(l.bias);
  std::vector<float>().swap(l.slopes);
}
void release(S8ConvLayer& l) {
  std::vector<std::int8_t>().swap(l.weights);
  std::vector<std::int32_t>().swap(l.bias);
}
const char* family_name(const ConvLayer&) {
  return "fp32";
}
const char* family_name(const S8ConvLayer&) {
  return "int8";
}

}  // namespace

template <typename Family>
std::size_t PackedConvRunner<Family>::packed_bytes(const Layer& layer, kernels::Isa isa) {
  const auto* k = choose(layer, isa);
  return k == nullptr ? 0 : bytes(layer, *k);
}

template <typename Family>
Result<PackedConvRunner<Family>> PackedConvRunner<Family>::create(Layer& layer, kernels::Isa isa,
                                                                  int threads) {
  PANONAV_RETURN_IF_ERROR(check_shape(layer));
  const auto* k = choose(layer, isa);
  if (k == nullptr) {
    return unsupported(std::string("no ") + family_name(layer) + " convolution kernel for ISA " +
                       kernels::isa_name(isa));
  }
  const std::size_t n = bytes(layer, *k);
  if (n == 0)
    return invalid_argument(std::string(family_name(layer)) + " convolution: invalid shape");
  PackedConvRunner r;
  r.packed_storage_ = AlignedBuffer(n);
  if (r.packed_storage_.failed()) return resource_exhausted("cannot allocate packed weights");
  PANONAV_RETURN_IF_ERROR(pack(layer, *k, r.packed_storage_.span(), &r.packed_));
  r.tasks_ = tasks(r.packed_, threads);
  r.scratch_per_worker_ = align_up(scratch_bytes(r.packed_));
  r.scratch_ = AlignedBuffer(r.scratch_per_worker_ * static_cast<std::size_t>(threads));
  release(layer);
  return r;
}

template <typename Family>
Status PackedConvRunner<Family>::check(const Args& args) const {
  return check_args(packed_, args);
}

template <typename Family>
void PackedConvRunner<Family>::run(const Args& args, ThreadPool& pool) const {
  std::byte* scratch = scratch_.data();
  const std::size_t per = scratch_per_worker_;
  pool.run(tasks_.count(), [&](int t, int worker) {
    run_task(packed_, args, tasks_, t, scratch + static_cast<std::size_t>(worker) * per);
  });
}

template class PackedConvRunner<F32ConvFamily>;
template class PackedConvRunner<S8ConvFamily>;

}  // namespace panonav::nn
