// SPDX-License-Identifier: Apache-2.0
#include "app/latency_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "app/overlay_cairo.hpp"
#include "app/overlay_scale.hpp"

namespace panonav::app {
namespace {

using draw::Align;
using draw::Rect;
namespace colours = draw::colours;

constexpr draw::Colour kP50{0.13, 0.33, 0.75};
constexpr draw::Colour kP99{0.84, 0.15, 0.16};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::round(v * 1000.0) / 1000.0);
  return buf;
}

// label_y apart from y: equal or close percentiles would print their labels on top of each other.
void percentile_line(cairo_t* cr, Rect plot, double y, double label_y, const std::string& label,
                     draw::Colour c) {
  cairo_move_to(cr, plot.x, std::round(y) + 0.5);
  cairo_line_to(cr, plot.right(), std::round(y) + 0.5);
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0);
  draw::set_colour(cr, c);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  draw::set_font(cr, 13.0, draw::Weight::kBold);
  draw::text(cr, plot.right() + 8.0, label_y + 4.5, label);
}

}  // namespace

Status draw_latency_plot(std::span<const double> latency_ms, double p50_ms, double p99_ms,
                         RgbImage& out) {
  PANONAV_ASSIGN_OR_RETURN(draw::Surface surface,
                           draw::make_surface(kLatencyPlotWidth, kLatencyPlotHeight));
  PANONAV_ASSIGN_OR_RETURN(draw::Context context, draw::make_context(surface.get()));
  cairo_t* cr = context.get();
  draw::set_colour(cr, colours::kBackground);
  cairo_paint(cr);

  const Rect plot{72.0, 44.0, kLatencyPlotWidth - 72.0 - 130.0, kLatencyPlotHeight - 44.0 - 56.0};
  draw::set_font(cr, 16.0, draw::Weight::kBold);
  draw::set_colour(cr, colours::kText);
  draw::text(cr, plot.x, 26.0, "latency per frame (frame in hand to its last CAN frame)");

  double top = std::max(p50_ms, p99_ms);
  for (double v : latency_ms) top = std::max(top, v);
  const double y_step = nice_axis_step(top * 1.1, 5);
  const double y_max = std::max(y_step, std::ceil(top * 1.1 / y_step - 1e-9) * y_step);
  const std::size_t n = latency_ms.size();
  const double x_span = n > 1 ? static_cast<double>(n - 1) : 1.0;
  const double x_step = std::max(1.0, nice_axis_step(x_span, 10));
  auto px = [&](double i) { return plot.x + plot.w * i / x_span; };
  auto py = [&](double ms) { return plot.bottom() - plot.h * ms / y_max; };

  // Grid and axes.
  draw::set_font(cr, 13.0);
  for (double v = 0.0; v <= y_max + 1e-9; v += y_step) {
    cairo_move_to(cr, plot.x, std::round(py(v)) + 0.5);
    cairo_line_to(cr, plot.right(), std::round(py(v)) + 0.5);
    draw::set_colour(cr, colours::kGrid, 0.5);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    draw::set_colour(cr, colours::kText);
    draw::text(cr, plot.x - 8.0, py(v) + 4.5, number(v), Align::kRight);
  }
  for (double i = 0.0; i <= x_span + 1e-9; i += x_step) {
    draw::set_colour(cr, colours::kText);
    cairo_move_to(cr, std::round(px(i)) + 0.5, plot.bottom());
    cairo_line_to(cr, std::round(px(i)) + 0.5, plot.bottom() + 5.0);
    cairo_stroke(cr);
    draw::text(cr, px(i), plot.bottom() + 20.0, number(i), Align::kCentre);
  }
  cairo_rectangle(cr, plot.x + 0.5, plot.y + 0.5, plot.w - 1.0, plot.h - 1.0);
  draw::set_colour(cr, colours::kGrid);
  cairo_stroke(cr);
  draw::set_colour(cr, colours::kText);
  draw::text(cr, plot.x + plot.w / 2.0, plot.bottom() + 42.0, "frame", Align::kCentre);
  cairo_save(cr);
  cairo_translate(cr, 22.0, plot.y + plot.h / 2.0);
  cairo_rotate(cr, -std::numbers::pi / 2.0);
  draw::text(cr, 0.0, 0.0, "latency (ms)", Align::kCentre);
  cairo_restore(cr);

  // The series: a line through measured frames, broken where one was skipped, and a dot on
  // each so that a run of a few frames still shows its points.
  bool open = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(latency_ms[i] >= 0.0)) {
      open = false;
      continue;
    }
    const double x = px(static_cast<double>(i)), y = py(latency_ms[i]);
    open ? cairo_line_to(cr, x, y) : cairo_move_to(cr, x, y);
    open = true;
  }
  draw::set_colour(cr, colours::kText, 0.75);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  const double dot = n > 200 ? 1.5 : 3.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(latency_ms[i] >= 0.0)) continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, px(static_cast<double>(i)), py(latency_ms[i]), dot, 0, 2 * std::numbers::pi);
  }
  cairo_fill(cr);
  const double y50 = py(p50_ms), y99 = py(p99_ms);
  percentile_line(cr, plot, y50, std::max(y50, y99 + 16.0),
                  "p50 " + number(std::round(p50_ms * 10) / 10) + " ms", kP50);
  percentile_line(cr, plot, y99, std::min(y99, y50 - 16.0),
                  "p99 " + number(std::round(p99_ms * 10) / 10) + " ms", kP99);
  if (n == 0) {
    draw::set_colour(cr, colours::kMutedText);
    draw::text(cr, plot.x + plot.w / 2.0, plot.y + plot.h / 2.0, "no frames were measured",
               Align::kCentre);
  }
  PANONAV_RETURN_IF_ERROR(draw::check(cr, "latency plot"));
  return draw::surface_to_rgb(surface.get(), out);
}

}  // namespace panonav::app
