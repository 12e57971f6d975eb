// SPDX-License-Identifier: Apache-2.0
#include "app/overlay.hpp"

#include <algorithm>
#include <cstddef>

#include "nav/polar_plot.hpp"
#include "vision/colormap.hpp"

namespace panonav::app {

Status draw_overlay(const float* input, const InferenceOutputs& out, const SectorScan& scan,
                    float max_range_m, vision::MutableImageView canvas) {
  const int w = out.width;
  const int h = out.height;
  if (canvas.width != overlay_width(w, h) || canvas.height != overlay_height(h)) {
    return invalid_argument("overlay: canvas is " + std::to_string(canvas.width) + "x" +
                            std::to_string(canvas.height) + ", expected " +
                            std::to_string(overlay_width(w, h)) + "x" +
                            std::to_string(overlay_height(h)));
  }
  // Half image, half class colour: the scene stays recognisable under the labels.
  for (int y = 0; y < h; ++y) {
    std::uint8_t* row = canvas.row(y);
    const float* in = input + static_cast<std::size_t>(y) * w * 3;
    const std::uint8_t* labels = out.labels + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const vision::Rgb8 c = vision::label_color(labels[x]);
      const std::uint8_t lab[3] = {c.r, c.g, c.b};
      for (int k = 0; k < 3; ++k) {
        const float v = std::clamp(in[3 * x + k], 0.0f, 1.0f) * 255.0f;
        row[3 * x + k] = static_cast<std::uint8_t>((v + lab[k]) * 0.5f + 0.5f);
      }
    }
  }
  const vision::MutableImageView depth_part{canvas.row(h), w, h, canvas.row_stride};
  PANONAV_RETURN_IF_ERROR(vision::colorize_depth({out.depth, w, h, static_cast<std::size_t>(w)},
                                                 max_range_m, depth_part));
  const vision::MutableImageView plot{canvas.data + static_cast<std::size_t>(w) * 3, 2 * h, 2 * h,
                                      canvas.row_stride};
  return nav::draw_polar_plot(scan, max_range_m, plot);
}

}  // namespace panonav::app
