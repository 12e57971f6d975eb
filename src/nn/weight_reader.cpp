// SPDX-License-Identifier: Apache-2.0
#include "nn/weight_reader.hpp"

#include <cmath>
#include <cstring>

namespace panonav::nn {

Result<std::vector<float>> WeightReader::read(const std::string& name, std::size_t count) const {
  std::vector<float> out(count, 0.0f);
  if (model_ == nullptr) return out;
  const TensorInfo* t = model_->find(name);
  if (t == nullptr) return not_found(model_->source_name() + ": missing tensor '" + name + "'");
  if (t->dtype != DType::kF32 || t->data.size() != count * sizeof(float)) {
    return invalid_argument(model_->source_name() + ": tensor '" + name + "' has " +
                            std::to_string(t->data.size()) + " bytes, the graph needs " +
                            std::to_string(count) + " float32 values");
  }
  std::memcpy(out.data(), t->data.data(), t->data.size());  // the mapping may be unaligned
  return out;
}

namespace {

template <typename T>
Result<std::vector<T>> read_typed(const Model* model, const std::string& name, std::size_t count,
                                  DType dtype) {
  std::vector<T> out(count, T{0});
  if (model == nullptr) return out;
  const TensorInfo* t = model->find(name);
  if (t == nullptr) return not_found(model->source_name() + ": missing tensor '" + name + "'");
  if (t->dtype != dtype || t->data.size() != count * sizeof(T)) {
    return invalid_argument(model->source_name() + ": tensor '" + name + "' is " +
                            dtype_name(t->dtype) + " of " + std::to_string(t->data.size()) +
                            " bytes, the graph needs " + std::to_string(count) + " " +
                            dtype_name(dtype) + " values");
  }
  std::memcpy(out.data(), t->data.data(), t->data.size());
  return out;
}

}  // namespace

Result<std::vector<std::int8_t>> WeightReader::read_i8(const std::string& name,
                                                       std::size_t count) const {
  return read_typed<std::int8_t>(model_, name, count, DType::kI8);
}

Result<std::vector<std::int32_t>> WeightReader::read_i32(const std::string& name,
                                                         std::size_t count) const {
  return read_typed<std::int32_t>(model_, name, count, DType::kI32);
}

Result<float> WeightReader::read_scalar(const std::string& name) const {
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> v, read(name, 1));
  return model_ == nullptr ? 1.0f : v[0];
}

Status WeightReader::batch_norm_affine(const std::string& prefix, int out,
                                       std::vector<double>& scale,
                                       std::vector<double>& shift) const {
  const auto n = static_cast<std::size_t>(out);
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> gamma, read(prefix + ".weight", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> beta, read(prefix + ".bias", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> mean, read(prefix + ".running_mean", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> var, read(prefix + ".running_var", n));
  scale.resize(n);
  shift.resize(n);
  for (std::size_t o = 0; o < n; ++o) {
    if (!(var[o] >= 0.0f)) {
      return invalid_argument(prefix + ".running_var[" + std::to_string(o) +
                              "] is negative or NaN");
    }
    scale[o] = static_cast<double>(gamma[o]) / std::sqrt(static_cast<double>(var[o]) + 1e-5);
    shift[o] = static_cast<double>(beta[o]) - static_cast<double>(mean[o]) * scale[o];
  }
  return Status::ok();
}

void WeightReader::scale_conv(const std::vector<double>& scale, const std::vector<double>* shift,
                              std::vector<float>& weights, std::vector<float>& bias) {
  const std::size_t n = scale.size();
  if (bias.empty()) bias.assign(n, 0.0f);
  const std::size_t per_out = weights.size() / n;
  for (std::size_t o = 0; o < n; ++o) {
    for (std::size_t j = 0; j < per_out; ++j) {
      float& w = weights[o * per_out + j];
      w = static_cast<float>(static_cast<double>(w) * scale[o]);
    }
    double b = static_cast<double>(bias[o]) * scale[o];
    if (shift != nullptr) b += (*shift)[o];
    bias[o] = static_cast<float>(b);
  }
}

Status WeightReader::fold_batch_norm(const std::string& prefix, int out,
                                     std::vector<float>& weights, std::vector<float>& bias) const {
  std::vector<double> scale, shift;
  PANONAV_RETURN_IF_ERROR(batch_norm_affine(prefix, out, scale, shift));
  scale_conv(scale, &shift, weights, bias);
  return Status::ok();
}

}  // namespace panonav::nn
