// SPDX-License-Identifier: Apache-2.0
// The overlay's depth panel: depth over this scene's own range with a labelled colour bar, so
// that a 3 m room uses the whole palette and its numbers can be read off.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "app/overlay_panels.hpp"
#include "app/overlay_scale.hpp"
#include "vision/colormap.hpp"

namespace panonav::app::draw {
namespace {

constexpr double kAxisH = 22.0;
constexpr double kBarW = 18.0;

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g m", std::round(v * 100.0) / 100.0);
  return buf;
}

void colour_bar(cairo_t* cr, Rect bar, const DepthBar& range) {
  const auto palette = vision::depth_palette();
  // Near at the bottom, far at the top: larger numbers higher, as on any chart's axis.
  cairo_pattern_t* ramp = cairo_pattern_create_linear(0, bar.bottom(), 0, bar.y);
  for (int i = 0; i < vision::kDepthPaletteSize; i += 5) {
    const vision::Rgb8 c = palette[static_cast<std::size_t>(i)];
    cairo_pattern_add_color_stop_rgb(ramp, i / 255.0, c.r / 255.0, c.g / 255.0, c.b / 255.0);
  }
  const vision::Rgb8 last = palette[vision::kDepthPaletteSize - 1];
  cairo_pattern_add_color_stop_rgb(ramp, 1.0, last.r / 255.0, last.g / 255.0, last.b / 255.0);
  cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
  cairo_set_source(cr, ramp);
  cairo_fill(cr);
  cairo_pattern_destroy(ramp);
  cairo_rectangle(cr, bar.x + 0.5, bar.y + 0.5, bar.w - 1.0, bar.h - 1.0);
  set_colour(cr, colours::kGrid);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);

  set_font(cr, kLabelSize);
  const int intervals =
      static_cast<int>(std::lround((range.hi_m - range.lo_m) / static_cast<double>(range.tick_m)));
  for (int k = 0; k <= intervals; ++k) {
    const double v = range.lo_m + k * static_cast<double>(range.tick_m);
    const double y = bar.bottom() - bar.h * k / intervals;
    set_colour(cr, colours::kText);
    cairo_move_to(cr, bar.right(), std::round(y) + 0.5);
    cairo_line_to(cr, bar.right() + 5.0, std::round(y) + 0.5);
    cairo_stroke(cr);
    text(cr, bar.right() + 8.0, y + kLabelSize * 0.35, metres(v));
  }
}

}  // namespace

Status draw_depth_panel(cairo_t* cr, Rect r, double image_w, const OverlayInputs& in,
                        OverlayGeometry* geometry) {
  const InferenceOutputs& o = in.outputs;
  const float scale = in.diagnostics != nullptr && in.diagnostics->depth_scale > 0.0f
                          ? in.diagnostics->depth_scale
                          : 1.0f;
  const DepthView depth{o.depth, o.width, o.height, static_cast<std::size_t>(o.width)};
  const DepthBar range = depth_bar_range(depth, scale);
  geometry->depth_lo_m = range.lo_m;
  geometry->depth_hi_m = range.hi_m;

  cairo_save(cr);
  char title[128];
  if (in.diagnostics != nullptr) {
    std::snprintf(title, sizeof title,
                  "depth in metres (network depth \u00d7 %.2f floor-fitted scale)",
                  static_cast<double>(scale));
  } else {
    std::snprintf(title, sizeof title, "depth in metres (network depth as it is)");
  }
  panel_title(cr, r, title);
  const double aspect = static_cast<double>(o.width) / o.height;
  const double h = std::min(r.h - kTitleHeight - kAxisH, image_w / aspect);
  const Rect img{r.x, r.y + kTitleHeight, std::floor(h * aspect), std::floor(h)};

  const auto palette = vision::depth_palette();
  const double lo = range.lo_m, span = range.hi_m - range.lo_m;
  int invalid = 0;
  auto surface = map_surface(o.width, o.height, [&](int x, int y) {
    const float d = o.depth[static_cast<std::size_t>(y) * o.width + x] * scale;
    if (!(d > 0.0f) || !std::isfinite(d)) {
      ++invalid;
      return pack(0, 0, 0);  // no palette entry is black
    }
    const double t = std::clamp((d - lo) / span, 0.0, 1.0);
    const vision::Rgb8 c = palette[static_cast<std::size_t>(std::lround(t * 255.0))];
    return pack(c.r, c.g, c.b);
  });
  if (!surface) return surface.status();
  paint_scaled(cr, surface->get(), img, /*crisp=*/true);
  colour_bar(cr, {img.right() + 16.0, img.y, kBarW, img.h}, range);

  set_font(cr, kLabelSize);
  set_colour(cr, colours::kMutedText);
  std::string note = "colour bar: 2nd\u201398th percentile of valid depth, rounded";
  if (invalid > 0) note += "; black: no depth (" + std::to_string(invalid) + " px)";
  text(cr, img.x, img.bottom() + 18.0, fit_text(cr, note, r.w));
  cairo_restore(cr);
  return Status::ok();
}

}  // namespace panonav::app::draw
