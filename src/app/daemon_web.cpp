// SPDX-License-Identifier: Apache-2.0
#include "app/daemon_web.hpp"

#include <memory>
#include <vector>

#include "app/overlay_renderer.hpp"

namespace panonav::app {

Result<std::unique_ptr<WebView>> start_daemon_web_view(const DaemonConfig& config,
                                                       const Engine& engine,
                                                       const Pipeline& pipeline, ViewTap& tap,
                                                       const std::string& version) {
  WebSources sources;
  sources.tap = &tap;
  sources.stats = [&pipeline] { return pipeline.stats(); };
  sources.latency = [&pipeline](LatencyHistogram::Snapshot* out) { pipeline.latency(out); };
  sources.alive = [&pipeline] { return pipeline.alive(); };
  sources.build = {version, config.model.path, engine.isa_name(), engine.precision()};
  auto names = std::make_shared<std::vector<std::string>>(engine.config().class_names);
  const std::string model = config.model.path.substr(config.model.path.find_last_of('/') + 1);
  const Footprint footprint = config.free_space.footprint;
  sources.render = [names, model, footprint](const ViewFrame& f, RgbImage& image) {
    OverlayInputs in;
    in.rgb = {f.input.data(), f.width, f.height, static_cast<std::size_t>(f.width) * 3};
    in.outputs.depth = f.depth.data();
    in.outputs.labels = f.labels.data();
    in.outputs.width = f.width;
    in.outputs.height = f.height;
    in.outputs.classes = static_cast<int>(names->size());
    in.scan = &f.scan;
    in.diagnostics = f.has_diagnostics ? &f.diagnostics : nullptr;
    in.class_names = *names;
    in.footprint = footprint;
    in.caption.frame_name = "live";
    in.caption.index = f.sequence;
    in.caption.timestamp_ns = static_cast<std::uint64_t>(f.camera_ns);
    in.caption.latency_ms = f.inference_ms;
    in.caption.model_name = model;
    return draw_overlay(in, image);
  };
  return WebView::start(config.web, std::move(sources));
}

}  // namespace panonav::app
