// SPDX-License-Identifier: Apache-2.0
// The replay's pictures in a build without cairo (PANONAV_WITH_CAIRO=OFF): they say so, and
// `panonav replay` writes its log and index page without them.
#include "app/latency_plot.hpp"
#include "app/overlay_renderer.hpp"

namespace panonav::app {
namespace {

Status without_cairo() {
  return unsupported(
      "this panonav was built without cairo (PANONAV_WITH_CAIRO=OFF): no overlay "
      "pictures");
}

}  // namespace

bool overlay_available() {
  return false;
}

void release_drawing_caches() {}

Status draw_overlay(const OverlayInputs&, RgbImage&, OverlayGeometry*) {
  return without_cairo();
}

Status draw_latency_plot(std::span<const double>, double, double, RgbImage&) {
  return without_cairo();
}

}  // namespace panonav::app
