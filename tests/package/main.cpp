// SPDX-License-Identifier: Apache-2.0
// Plans the published configuration through the installed public headers and library.
#include <panonav/engine.hpp>

#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  panonav::FredsnetConfig published;
  auto plan = panonav::Engine::plan(published, {});
  if (!plan) {
    std::fprintf(stderr, "%s\n", plan.status().to_string().c_str());
    return 1;
  }
  std::printf("published FreDSNet: %.2f GMAC/frame, arena %zu bytes\n",
              static_cast<double>(plan->macs_per_frame) * 1e-9, plan->memory.arena_bytes);
  if (argc > 1) {  // a model file: load it and run one frame of zeros
    auto model = panonav::Model::load(argv[1]);
    if (!model) {
      std::fprintf(stderr, "%s\n", model.status().to_string().c_str());
      return 1;
    }
    auto engine = panonav::Engine::create(*model, {});
    if (!engine) return 1;
    const auto& c = model->config();
    std::vector<float> rgb(static_cast<std::size_t>(c.input_h) * c.input_w * 3, 0.5f);
    panonav::InferenceOutputs out;
    if (!engine->run(rgb.data(), 0, &out)) return 1;
    std::printf("ran %dx%d, depth[0] = %f\n", out.width, out.height, out.depth[0]);
  }
  return 0;
}
