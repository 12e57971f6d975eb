// SPDX-License-Identifier: Apache-2.0
// The overlay's caption: which frame this is and how it was made, so that a picture taken out
// of its folder still says where it came from.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/overlay_panels.hpp"

namespace panonav::app::draw {
namespace {

struct Field {
  std::string label, value;
};

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

void draw_caption(cairo_t* cr, Rect r, const OverlayInputs& in) {
  const OverlayCaption& c = in.caption;
  cairo_save(cr);
  set_colour(cr, colours::kCaptionBand);
  cairo_rectangle(cr, r.x, r.y, r.w, r.h);
  cairo_fill(cr);

  constexpr double kSize = 16.0, kPad = 14.0, kFieldGap = 26.0;
  const double baseline = r.y + (r.h + kSize * 0.7) / 2.0;
  std::vector<Field> fields = {
      {"frame", std::to_string(c.index)},
      {"t", format("%.3f s", static_cast<double>(c.timestamp_ns) * 1e-9)},
      {"latency", c.latency_ms >= 0.0 ? format("%.1f ms", c.latency_ms) : "not measured"},
      {"depth scale", in.diagnostics != nullptr
                          ? format("\u00d7%.2f", static_cast<double>(in.diagnostics->depth_scale))
                          : "none (raw depth)"},
      {"model", c.model_name},
  };
  // The name first and in bold: it is what a reader looks the frame up by.
  set_font(cr, kSize + 1.0, Weight::kBold);
  const std::string name = fit_text(cr, c.frame_name.empty() ? "(unnamed)" : c.frame_name, 360.0);
  set_colour(cr, colours::kCaptionText);
  text(cr, r.x + kPad, baseline, name);
  double x = r.x + kPad + text_width(cr, name) + kFieldGap;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    set_font(cr, kSize);
    const double label_w = text_width(cr, fields[i].label + " ");
    set_font(cr, kSize, Weight::kBold);
    // The last field (the model's name, the longest) takes what room is left.
    const bool last = i + 1 == fields.size();
    const std::string value =
        last ? fit_text(cr, fields[i].value, r.right() - kPad - x - label_w) : fields[i].value;
    set_font(cr, kSize);
    set_colour(cr, colours::kCaptionText, 0.7);
    text(cr, x, baseline, fields[i].label + " ");
    set_font(cr, kSize, Weight::kBold);
    set_colour(cr, colours::kCaptionText);
    text(cr, x + label_w, baseline, value);
    x += label_w + text_width(cr, value) + kFieldGap;
  }
  cairo_restore(cr);
}

}  // namespace panonav::app::draw
