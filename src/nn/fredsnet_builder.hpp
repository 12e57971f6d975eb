// SPDX-License-Identifier: Apache-2.0
// Builds the FreDSNet graph of docs/FREDSNET.md from a configuration, binding weights by their
// published names (docs/MODEL_FORMAT.md). Algebraic rewrites that keep the maths:
//  - every BatchNorm is folded into the convolution before it;
//  - FastFC's conv_ll(loc) + conv_gl(glo) is one 3x3 convolution over the whole input;
//  - FastFC's BN(conv_gg(glo) + conv_lg(loc)) is conv_lg into the output, then Spectra's
//    outConv accumulated onto it, both scaled by the folded BN;
//  - residual adds and learned-scalar adds are convolution or resize epilogues.
// Every graph comes from the one topology walk (model/fredsnet_topology.hpp) that also gives
// the checkpoint's tensor list, so the graphs and the file format cannot drift apart.
#pragma once

#include "nn/graph.hpp"
#include "panonav/model.hpp"
#include "panonav/status.hpp"

namespace panonav::nn {

// The three graphs:
//  - kFp32: the fused fp32 graph above;
//  - kInt8 (config.is_int8()): the int8 graph of docs/QUANTISATION.md, "The int8 engine graph": the
//    same network without the fp32 fusions that int8 cannot express (residual epilogues and
//    accumulating resizes become int8 adds, FastFC's conv_lg + outConv an int8 add then a
//    PReLU add), int8 tensors named and parameterised by the file's activations, each FastFC
//    spectral path a float island;
//  - kCalibration: the int8 graph's operators and tensors over fp32 weights, in fp32, so that
//    calibration observes exactly the tensors the int8 graph quantises.
enum class GraphMode : std::uint8_t { kFp32, kInt8, kCalibration };

// `model` may be null for a shape-only graph (planning, MAC counts). kInt8 needs an int8
// config, the others an fp32 one.
Result<Graph> build_fredsnet(const FredsnetConfig& config, const Model* model,
                             GraphMode mode = GraphMode::kFp32);

}  // namespace panonav::nn
