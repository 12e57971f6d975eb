// SPDX-License-Identifier: Apache-2.0
// Builds the FreDSNet graph of FREDSNET_SPEC.md from a configuration, binding weights by their
// published names (docs/MODEL_FORMAT.md). Algebraic rewrites that keep the maths:
//  - every BatchNorm is folded into the convolution before it;
//  - FastFC's conv_ll(loc) + conv_gl(glo) is one 3x3 convolution over the whole input;
//  - FastFC's BN(conv_gg(glo) + conv_lg(loc)) is conv_lg into the output, then Spectra's
//    outConv accumulated onto it, both scaled by the folded BN;
//  - residual adds and learned-scalar adds are convolution or resize epilogues.
#pragma once

#include "nn/graph.hpp"
#include "panonav/model.hpp"
#include "panonav/status.hpp"

namespace panonav::nn {

// `model` may be null for a shape-only graph (planning, MAC counts).
Result<Graph> build_fredsnet(const FredsnetConfig& config, const Model* model);

}  // namespace panonav::nn
