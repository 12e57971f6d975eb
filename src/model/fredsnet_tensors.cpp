// SPDX-License-Identifier: Apache-2.0
// The tensor list of docs/MODEL_FORMAT.md: the published PyTorch names and shapes of exactly
// the parameters the forward pass reads. It is derived from the one topology walk the engine's
// graphs also come from (model/fredsnet_topology.hpp), so the order follows the forward pass;
// inside a module it follows PyTorch's registration order, which is also the order of the
// module's state_dict.
#include <array>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/fredsnet_topology.hpp"
#include "panonav/model.hpp"

namespace panonav {
namespace {

using Act = FredsnetAct;

class TensorList {
 public:
  explicit TensorList(const FredsnetConfig& cfg) : cfg_(cfg) {}

  void add(std::string name, std::vector<std::int64_t> shape) {
    out_.push_back(TensorSpec{std::move(name), std::move(shape)});
  }

  void batch_norm(const std::string& p, std::int64_t n) {
    for (const char* field : {".weight", ".bias", ".running_mean", ".running_var"}) {
      add(p + field, {n});
    }
  }

  // CircConv: the unused bn/prelu that every CircConv owns are not stored.
  void circ_conv(const std::string& p, std::int64_t in, std::int64_t out, std::int64_t k, Act act,
                 bool bn) {
    add(p + ".Conv.weight", {out, in, k, k});
    add(p + ".Conv.bias", {out});
    if (bn) batch_norm(p + ".bn", out);
    if (act == Act::kPrelu) add(p + ".prelu.weight", {out});
  }

  void wconv(const std::string& p, std::int64_t in, std::int64_t out, Act act) {
    const std::int64_t q = in / 4;
    circ_conv(p + ".layer1.0", in, q, 1, act, true);
    circ_conv(p + ".layer1.2", q, q, 3, act, true);
    circ_conv(p + ".layer1.4", q, out, 1, act, true);
  }

  // Spectra keeps AF1/AF2 and drops their duplicates inConv.2/midConv.2.
  void spectra(const std::string& p, std::int64_t c) {
    const std::int64_t m = c / 2;
    add(p + ".inConv.0.weight", {m, c, 1, 1});
    add(p + ".inConv.0.bias", {m});
    batch_norm(p + ".inConv.1", m);
    add(p + ".AF1.weight", {m});
    add(p + ".midConv.0.weight", {m, m, 1, 1});
    add(p + ".midConv.0.bias", {m});
    batch_norm(p + ".midConv.1", m);
    add(p + ".AF2.weight", {m});
    add(p + ".outConv.weight", {c, m, 1, 1});
    add(p + ".outConv.bias", {c});
  }

  // FastFC keeps bnaf1.1/bnaf2.1 and drops their duplicates AF1/AF2.
  void fast_fc(const std::string& p, std::int64_t c) {
    const std::int64_t h = c / 2;
    for (const char* conv : {".conv_ll", ".conv_lg", ".conv_gl"}) {
      add(p + conv + ".weight", {h, h, 3, 3});
      add(p + conv + ".bias", {h});
    }
    spectra(p + ".conv_gg", h);
    batch_norm(p + ".bnaf1.0", h);
    add(p + ".bnaf1.1.weight", {h});
    batch_norm(p + ".bnaf2.0", h);
    add(p + ".bnaf2.1.weight", {h});
  }

  // The visitor of walk_fredsnet (model/fredsnet_topology.hpp): values are channel counts,
  // and each block adds its module's parameters in state_dict order.
  using Value = std::int64_t;
  Result<std::int64_t> input() { return std::int64_t{3}; }

  Result<std::int64_t> stem(const std::string& p, std::int64_t) {
    add(p + "conv1.weight", {cfg_.stem_width, 3, 7, 7});
    batch_norm(p + "bn1", cfg_.stem_width);
    return std::int64_t{cfg_.stem_width};
  }

  Result<std::int64_t> resnet_block(const std::string& p, std::int64_t in, int planes, int stride) {
    const FredsnetResnetBlock blk =
        fredsnet_resnet_block(cfg_, static_cast<int>(in), planes, stride);
    std::int64_t c = in;
    for (int i = 0; i < blk.count; ++i) {
      const FredsnetResnetConv& rc = blk.convs[static_cast<std::size_t>(i)];
      add(p + "." + rc.conv + ".weight", {rc.out_c, c, rc.k, rc.k});
      batch_norm(p + "." + rc.bn, rc.out_c);
      c = rc.out_c;
    }
    if (blk.downsample) {
      add(p + ".downsample.0.weight", {c, in, 1, 1});
      batch_norm(p + ".downsample.1", c);
    }
    return c;
  }

  Result<std::int64_t> fourier_block(const std::string& p, std::int64_t c) {
    fast_fc(p + ".block.0", c);
    return c;
  }

  Result<std::int64_t> down(const std::string&, std::int64_t c) { return c; }

  Result<std::int64_t> wconv(const std::string& p, std::int64_t in, int out, FredsnetAct act,
                             const std::int64_t*, const std::string& alpha) {
    wconv(p, in, out, act);
    if (!alpha.empty()) add(alpha, {1});
    return std::int64_t{out};
  }

  Result<std::int64_t> up(const std::string&, std::int64_t c, const std::int64_t*,
                          const std::string& alpha) {
    if (!alpha.empty()) add(alpha, {1});
    return c;
  }

  Result<std::int64_t> head(const FredsnetHead& h, const std::int64_t* const* inputs, int n) {
    const std::string p = h.prefix;
    for (int i = 0; i < n; ++i) {
      wconv(p + ".ScaleMediator." + std::to_string(i) + ".0", *inputs[i], cfg_.head_width,
            h.mediator_act);
    }
    for (int i = 1; i < n; ++i) add(p + ".alphas." + std::to_string(i), {1});
    circ_conv(p + h.out_conv, cfg_.head_width, h.out_channels, 3, FredsnetAct::kRelu, h.out_bn);
    return std::int64_t{h.out_channels};
  }

  Status finish(std::int64_t, std::int64_t) { return Status::ok(); }

  std::vector<TensorSpec> take() { return std::move(out_); }

 private:
  const FredsnetConfig& cfg_;
  std::vector<TensorSpec> out_;
};

}  // namespace

namespace {

bool ends_with(const std::string& s, std::string_view tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string strip(const std::string& s, std::string_view tail) {
  return s.substr(0, s.size() - tail.size());
}

// Spectral convolutions of a float island keep their fp32 tensors (and their BatchNorm).
bool in_float_island(const std::string& name, const FredsnetConfig& config) {
  return config.quantisation.spectral == SpectralPrecision::kFloat &&
         name.find(".conv_gg.midConv.") != std::string::npos;
}

// The fp32 list rewritten to the int8 layout of docs/MODEL_FORMAT.md.
std::vector<TensorSpec> int8_tensors(std::vector<TensorSpec> fp32, const FredsnetConfig& config) {
  std::set<std::string> convs, bns;  // prefixes
  for (const TensorSpec& t : fp32) {
    if (in_float_island(t.name, config)) continue;
    if (ends_with(t.name, ".weight") && t.shape.size() == 4) convs.insert(strip(t.name, ".weight"));
    if (ends_with(t.name, ".running_mean")) bns.insert(strip(t.name, ".running_mean"));
  }
  std::vector<TensorSpec> out;
  for (TensorSpec& t : fp32) {
    const std::size_t dot = t.name.rfind('.');
    const std::string prefix = t.name.substr(0, dot);
    if (bns.count(prefix) != 0) continue;  // folded into its convolution(s)
    if (convs.count(prefix) != 0) {
      if (ends_with(t.name, ".bias")) continue;  // bias_q carries it
      const std::int64_t o = t.shape[0];
      out.push_back(TensorSpec{prefix + ".qweight", t.shape, DType::kI8});
      out.push_back(TensorSpec{prefix + ".wscale", {o}, DType::kF32});
      out.push_back(TensorSpec{prefix + ".bias_q", {o}, DType::kI32});
      continue;
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

std::vector<TensorSpec> expected_tensors(const FredsnetConfig& config) {
  TensorList list(config);
  // The list's visitor cannot fail: every block returns a value.
  (void)walk_fredsnet(config, list);
  if (config.is_int8()) return int8_tensors(list.take(), config);
  return list.take();
}

}  // namespace panonav
