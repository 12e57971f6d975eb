// SPDX-License-Identifier: Apache-2.0
#include "nn/fredsnet_builder.hpp"

#include "nn/graph_builder.hpp"

namespace panonav::nn {

Result<Graph> build_fredsnet(const FredsnetConfig& config, const Model* model, GraphMode mode) {
  if (config.is_int8()) {
    if (config.quantisation.spectral != SpectralPrecision::kFloat) {
      return unsupported(std::string("quantisation.spectral \"") +
                         precision_name(config.quantisation.spectral) +
                         "\": this engine runs FastFC's spectral path as a float island only "
                         "(\"float\")");
    }
    mode = GraphMode::kInt8;
  } else if (mode == GraphMode::kInt8) {
    return invalid_argument("an int8 graph needs an int8 model (precision \"int8\")");
  }
  if (mode == GraphMode::kFp32) return build_fused_graph(config, model);
  return build_decomposed_graph(config, model, mode);
}

}  // namespace panonav::nn
