// SPDX-License-Identifier: Apache-2.0
// The overlay's camera panel: what the network saw with what it called each pixel, and which
// colour means which class, so that a mislabelled floor is seen as such at a glance.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/overlay_panels.hpp"
#include "vision/colormap.hpp"

namespace panonav::app::draw {
namespace {

constexpr double kLegendW = 150.0;
constexpr double kAxisH = 22.0;
constexpr double kRowH = 19.0;

std::uint8_t to_byte(float v) {
  if (!(v > 0.0f)) return 0;  // NaN too
  return static_cast<std::uint8_t>(std::lround(std::min(v, 1.0f) * 255.0f));
}

std::string class_name(const OverlayInputs& in, int label) {
  if (static_cast<std::size_t>(label) < in.class_names.size() &&
      !in.class_names[static_cast<std::size_t>(label)].empty()) {
    return in.class_names[static_cast<std::size_t>(label)];
  }
  return "class " + std::to_string(label);
}

// Azimuth along the panorama (docs/SECTORS.md): the centre column looks forward, azimuth grows
// to the left, both edges look behind. Named as the polar plot names its bearings.
void bearing_axis(cairo_t* cr, Rect image) {
  struct Tick {
    double at;
    const char* label;
    Align align;
  };
  static constexpr Tick kTicks[] = {{0.0, "180\u00b0 behind", Align::kLeft},
                                    {0.25, "90\u00b0 left", Align::kCentre},
                                    {0.5, "0\u00b0 forward", Align::kCentre},
                                    {0.75, "\u221290\u00b0 right", Align::kCentre},
                                    {1.0, "behind", Align::kRight}};
  set_font(cr, kLabelSize);
  for (const Tick& t : kTicks) {
    const double x = image.x + t.at * image.w;
    set_colour(cr, colours::kGrid);
    cairo_move_to(cr, x, image.bottom());
    cairo_line_to(cr, x, image.bottom() + 5.0);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    set_colour(cr, colours::kMutedText);
    text(cr, x, image.bottom() + 18.0, t.label, t.align);
  }
}

void legend(cairo_t* cr, Rect r, const OverlayInputs& in) {
  const InferenceOutputs& o = in.outputs;
  std::array<long, 256> count{};
  for (long i = 0, n = static_cast<long>(o.width) * o.height; i < n; ++i) ++count[o.labels[i]];
  std::vector<int> present;
  for (int l = 0; l < 256; ++l) {
    if (count[static_cast<std::size_t>(l)] > 0) present.push_back(l);
  }
  // The largest classes first: the ones a reader is looking at.
  std::stable_sort(present.begin(), present.end(), [&](int a, int b) {
    return count[static_cast<std::size_t>(a)] > count[static_cast<std::size_t>(b)];
  });
  const double total = static_cast<double>(o.width) * o.height;

  set_font(cr, kLabelSize, Weight::kBold);
  set_colour(cr, colours::kText);
  text(cr, r.x, r.y + kLabelSize, "class");
  text(cr, r.right(), r.y + kLabelSize, "pixels", Align::kRight);
  const int rows = std::max(1, static_cast<int>((r.h - kRowH) / kRowH));
  const int shown =
      static_cast<int>(present.size()) <= rows ? static_cast<int>(present.size()) : rows - 1;
  set_font(cr, kLabelSize);
  double y = r.y + kRowH + 4.0;
  for (int k = 0; k < shown; ++k, y += kRowH) {
    const int l = present[static_cast<std::size_t>(k)];
    const vision::Rgb8 c = vision::label_color(static_cast<std::uint8_t>(l));
    cairo_rectangle(cr, r.x + 0.5, y + 0.5, 14.0, 14.0);
    cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
    cairo_fill_preserve(cr);
    set_colour(cr, colours::kMutedText);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    char share[16];
    const double percent = 100.0 * count[static_cast<std::size_t>(l)] / total;
    // A class that is there never reads as 0 %.
    std::snprintf(share, sizeof share, percent < 0.5 ? "<1 %%" : "%.0f %%", percent);
    set_colour(cr, colours::kText);
    text(cr, r.x + 22.0, y + 12.0, fit_text(cr, class_name(in, l), r.w - 22.0 - 44.0));
    set_colour(cr, colours::kMutedText);
    text(cr, r.right(), y + 12.0, share, Align::kRight);
  }
  if (shown < static_cast<int>(present.size())) {
    char more[32];
    std::snprintf(more, sizeof more, "+%zu more", present.size() - static_cast<std::size_t>(shown));
    set_colour(cr, colours::kMutedText);
    text(cr, r.x + 22.0, y + 12.0, more);
  }
}

}  // namespace

Status draw_panorama_panel(cairo_t* cr, Rect r, const OverlayInputs& in, Rect* image) {
  const InferenceOutputs& o = in.outputs;
  const FloatImageView& rgb = in.rgb;
  cairo_save(cr);
  panel_title(cr, r, "camera, coloured by semantic class (half blended)");
  const double aspect = static_cast<double>(o.width) / o.height;
  const double h = std::min(r.h - kTitleHeight - kAxisH, (r.w - kLegendW - 12.0) / aspect);
  const Rect img{r.x, r.y + kTitleHeight, std::floor(h * aspect), std::floor(h)};

  auto camera = map_surface(rgb.width, rgb.height, [&](int x, int y) {
    const float* p = rgb.row(y) + 3 * x;
    return pack(to_byte(p[0]), to_byte(p[1]), to_byte(p[2]));
  });
  if (!camera) return camera.status();
  auto classes = map_surface(o.width, o.height, [&](int x, int y) {
    const vision::Rgb8 c = vision::label_color(o.labels[static_cast<std::size_t>(y) * o.width + x]);
    return pack(c.r, c.g, c.b);
  });
  if (!classes) return classes.status();
  // Half and half: the scene stays recognisable under its labels.
  paint_scaled(cr, camera->get(), img, /*crisp=*/false);
  paint_scaled(cr, classes->get(), img, /*crisp=*/true, 0.5);
  cairo_rectangle(cr, img.x + 0.5, img.y + 0.5, img.w - 1.0, img.h - 1.0);
  set_colour(cr, colours::kGrid);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  bearing_axis(cr, img);
  legend(cr, {img.right() + 16.0, img.y, r.right() - img.right() - 16.0, img.h + kAxisH}, in);
  cairo_restore(cr);
  *image = img;
  return Status::ok();
}

}  // namespace panonav::app::draw
