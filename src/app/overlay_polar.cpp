// SPDX-License-Identifier: Apache-2.0
// The overlay's polar plot: the scan as the robot would sketch it from above, with distances in
// metres, the directions named, and the nearest obstacle pointed out in words as well.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "app/overlay_panels.hpp"
#include "app/overlay_scale.hpp"
#include "app/scan_summary.hpp"

namespace panonav::app::draw {
namespace {

constexpr double kLegendH = 92.0;
constexpr double kLabelMargin = 44.0;  // around the rim, for the bearing labels
constexpr double kPi = std::numbers::pi;

// The robot frame (REP 103: x forward, y left, metres) in picture pixels: forward is up and the
// robot's left is the picture's left, as seen from above.
struct Plot {
  double cx = 0, cy = 0, ppm = 1, radius_m = 1;
  void px(double x, double y, double* u, double* v) const {
    *u = cx - y * ppm;
    *v = cy - x * ppm;
  }
  // Paths built after this are in robot metres; angles run counter-clockwise from forward.
  void enter(cairo_t* cr) const {
    cairo_matrix_t m;
    cairo_matrix_init(&m, 0.0, -ppm, -ppm, 0.0, cx, cy);
    cairo_save(cr);
    cairo_transform(cr, &m);
  }
};

std::string bearing_text(double deg) {
  char buf[32];
  const bool whole = std::fabs(deg - std::round(deg)) < 0.05;
  std::snprintf(buf, sizeof buf, whole ? "%.0f\u00b0" : "%.1f\u00b0", deg);
  std::string s = buf;
  if (deg < 0) s = "\u2212" + s.substr(1);  // a real minus sign
  return s;
}

std::string metres_text(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, m < 10.0 ? "%.2f m" : "%.1f m", m);
  return buf;
}

// Sector i's range as drawn: at most the rim, and at the centre when it is not a number (cairo
// latches an error on a NaN radius and draws nothing more).
double drawn_radius(const Plot& p, const OverlayInputs& in, int i) {
  const double r = sector_radius_m(*in.scan, in.footprint, i);
  return r > 0.0 ? std::min(r, p.radius_m) : 0.0;
}

void wedge(cairo_t* cr, double lo, double hi, double r) {
  cairo_move_to(cr, 0, 0);
  cairo_arc(cr, 0, 0, r, lo, hi);
  cairo_close_path(cr);
}

// Diagonal lines over `b`, drawn within the current clip.
void hatch(cairo_t* cr, Rect b, double spacing) {
  for (double d = -b.h; d < b.w; d += spacing) {
    cairo_move_to(cr, b.x + d, b.bottom());
    cairo_line_to(cr, b.x + d + b.h, b.y);
  }
  set_colour(cr, colours::kUnknown, 0.85);
  cairo_set_line_width(cr, 1.2);
  cairo_stroke(cr);
}

void fill_unknown(cairo_t* cr, Rect bounds) {
  set_colour(cr, colours::kUnknown, 0.22);
  cairo_fill_preserve(cr);
  cairo_save(cr);
  cairo_clip(cr);
  hatch(cr, bounds, 7.0);
  cairo_restore(cr);
}

void fill_sectors(cairo_t* cr, const Plot& p, const OverlayInputs& in) {
  const SectorScan& scan = *in.scan;
  const double half = scan.angle_increment_rad / 2.0;
  const Rect bounds{p.cx - p.radius_m * p.ppm, p.cy - p.radius_m * p.ppm, 2 * p.radius_m * p.ppm,
                    2 * p.radius_m * p.ppm};
  // One path per state, filled once: wedges filled one by one leave hairline seams between
  // neighbours where their anti-aliased edges meet.
  p.enter(cr);
  for (int i = 0; i < scan.count; ++i) {
    if (scan.sectors[static_cast<std::size_t>(i)].state == SectorState::kUnknown) continue;
    const double c = scan.centre_angle_rad(i);
    wedge(cr, c - half, c + half, drawn_radius(p, in, i));
  }
  cairo_restore(cr);
  set_colour(cr, colours::kFree, 0.45);
  cairo_fill(cr);

  p.enter(cr);
  bool any_unknown = false;
  for (int i = 0; i < scan.count; ++i) {
    if (scan.sectors[static_cast<std::size_t>(i)].state != SectorState::kUnknown) continue;
    const double c = scan.centre_angle_rad(i);
    wedge(cr, c - half, c + half, p.radius_m);
    any_unknown = true;
  }
  cairo_restore(cr);
  if (any_unknown) {
    fill_unknown(cr, bounds);
  }
  cairo_new_path(cr);
}

void obstacle_outline(cairo_t* cr, const Plot& p, const OverlayInputs& in) {
  const SectorScan& scan = *in.scan;
  const double half = scan.angle_increment_rad / 2.0;
  // Obstacles as one bold line where they are, the free wedges ending on it: each sector's arc,
  // joined to its neighbour's by the radial step between them, so that a wall reads as a wall
  // and not as dashes. A run starts after a sector that is not an obstacle; a scan that is
  // obstacle all round is a closed outline.
  int start = -1;
  for (int i = 0; i < scan.count && start < 0; ++i) {
    if (scan.sectors[static_cast<std::size_t>(i)].state != SectorState::kObstacle) start = i;
  }
  p.enter(cr);
  bool in_run = false;
  for (int k = 0; k < scan.count; ++k) {
    const int i = start < 0 ? k : (start + 1 + k) % scan.count;
    if (scan.sectors[static_cast<std::size_t>(i)].state != SectorState::kObstacle) {
      in_run = false;
      continue;
    }
    const double c = scan.centre_angle_rad(i);
    const double r = drawn_radius(p, in, i);
    if (!in_run) cairo_new_sub_path(cr);
    cairo_arc(cr, 0, 0, r, c - half, c + half);  // from a current point: the step comes first
    in_run = true;
  }
  if (start < 0) cairo_close_path(cr);
  cairo_restore(cr);
  set_colour(cr, colours::kObstacle);
  cairo_set_line_width(cr, 4.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_stroke(cr);
}

void rings(cairo_t* cr, const Plot& p, const PolarScale& s) {
  // Spokes every 30 degrees, then the rings over them.
  for (int deg = 0; deg < 360; deg += 30) {
    double u, v;
    const double a = deg * kPi / 180.0;
    p.px(p.radius_m * std::cos(a), p.radius_m * std::sin(a), &u, &v);
    cairo_move_to(cr, p.cx, p.cy);
    cairo_line_to(cr, u, v);
  }
  set_colour(cr, colours::kGrid, 0.5);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (int k = 1; k <= s.rings; ++k) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.cx, p.cy, k * s.ring_step_m * p.ppm, 0, 2 * kPi);
    set_colour(cr, colours::kGrid, k == s.rings ? 1.0 : 0.8);
    cairo_set_line_width(cr, k == s.rings ? 1.6 : 1.0);
    cairo_stroke(cr);
  }
}

// Over the data, so that no obstacle line crosses out a distance.
void labels(cairo_t* cr, const Plot& p, const PolarScale& s) {
  const double rim = p.radius_m * p.ppm;
  // Ring labels down the "behind" spoke, where the forward arrow and the sides are not.
  set_font(cr, kLabelSize);
  set_colour(cr, colours::kText);
  for (int k = 1; k <= s.rings; ++k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g m", k * s.ring_step_m);
    boxed_text(cr, p.cx + 4.0, p.cy + k * s.ring_step_m * p.ppm - 4.0, buf);
  }
  // Bearings outside the rim, counter-clockwise from forward as the scan's own angles run.
  set_font(cr, 12.0);
  for (int deg = -150; deg <= 180; deg += 30) {
    if (deg == 0) continue;  // the forward arrow stands there
    const double a = deg * kPi / 180.0;
    double u, v;
    p.px((p.radius_m + 20.0 / p.ppm) * std::cos(a), (p.radius_m + 20.0 / p.ppm) * std::sin(a), &u,
         &v);
    set_colour(cr, deg % 90 == 0 ? colours::kText : colours::kMutedText);
    // The sides are named as well, on a second line so that the plot keeps its width.
    const bool side = deg == 90 || deg == -90;
    text(cr, u, v + (side ? -2.0 : 4.0), bearing_text(deg), Align::kCentre);
    if (side) text(cr, u, v + 13.0, deg == 90 ? "left" : "right", Align::kCentre);
  }
  // The robot's forward direction: an arrow out of the top of the rim.
  const double top = p.cy - rim - 6.0;
  cairo_move_to(cr, p.cx, top);
  cairo_line_to(cr, p.cx, top - 24.0);
  set_colour(cr, colours::kRobot);
  cairo_set_line_width(cr, 2.5);
  cairo_stroke(cr);
  cairo_move_to(cr, p.cx, top - 32.0);
  cairo_line_to(cr, p.cx - 7.0, top - 20.0);
  cairo_line_to(cr, p.cx + 7.0, top - 20.0);
  cairo_close_path(cr);
  cairo_fill(cr);
  set_font(cr, kLabelSize, Weight::kBold);
  text(cr, p.cx + 12.0, top - 16.0, "forward 0\u00b0");
}

void robot(cairo_t* cr, const Plot& p, const Footprint& fp) {
  if (fp.count >= 3) {
    for (int k = 0; k < fp.count; ++k) {
      double u, v;
      p.px(fp.xy[static_cast<std::size_t>(k)][0], fp.xy[static_cast<std::size_t>(k)][1], &u, &v);
      k == 0 ? cairo_move_to(cr, u, v) : cairo_line_to(cr, u, v);
    }
    cairo_close_path(cr);
    set_colour(cr, colours::kRobot, 0.18);
    cairo_fill_preserve(cr);
    set_colour(cr, colours::kRobot);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  }
  // The robot itself in pixels, not metres: it must show on a 20 m plot too.
  cairo_move_to(cr, p.cx, p.cy - 9.0);
  cairo_line_to(cr, p.cx - 6.0, p.cy + 6.0);
  cairo_line_to(cr, p.cx, p.cy + 3.0);
  cairo_line_to(cr, p.cx + 6.0, p.cy + 6.0);
  cairo_close_path(cr);
  set_colour(cr, colours::kRobot);
  cairo_fill(cr);
}

// A marker of fixed pixel size, so that an obstacle 1 cm away is as plain as one 5 m away.
void nearest_marker(cairo_t* cr, const Plot& p, const OverlayInputs& in, const NearestObstacle& n) {
  const double r = drawn_radius(p, in, n.sector);
  const double a = in.scan->centre_angle_rad(n.sector);
  double u, v;
  p.px(r * std::cos(a), r * std::sin(a), &u, &v);
  cairo_move_to(cr, p.cx, p.cy);
  cairo_line_to(cr, u, v);
  const double dash[] = {4.0, 3.0};
  cairo_set_dash(cr, dash, 2, 0);
  set_colour(cr, colours::kText, 0.8);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_arc(cr, u, v, 9.0, 0, 2 * kPi);
  set_colour(cr, colours::kBackground);
  cairo_fill(cr);
  cairo_arc(cr, u, v, 6.5, 0, 2 * kPi);
  set_colour(cr, colours::kObstacle);
  cairo_fill_preserve(cr);
  set_colour(cr, colours::kText);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  // The words beside it, on the side away from the robot (to the upper right when it is
  // on top of the robot).
  double dx = u - p.cx, dy = v - p.cy;
  const double len = std::hypot(dx, dy);
  if (len < 12.0) {
    dx = 0.7;
    dy = -0.7;
  } else {
    dx /= len;
    dy /= len;
  }
  set_font(cr, kLabelSize + 1.0, Weight::kBold);
  set_colour(cr, colours::kText);
  boxed_text(cr, u + dx * 16.0, v + dy * 16.0 + 5.0,
             metres_text(n.range_m) + " at " + bearing_text(n.bearing_deg),
             dx < -0.3  ? Align::kRight
             : dx > 0.3 ? Align::kLeft
                        : Align::kCentre);
}

void swatch_free(cairo_t* cr, Rect b) {
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  set_colour(cr, colours::kFree, 0.45);
  cairo_fill(cr);
}
void swatch_obstacle(cairo_t* cr, Rect b) {
  cairo_move_to(cr, b.x, b.y + b.h / 2);
  cairo_line_to(cr, b.right(), b.y + b.h / 2);
  set_colour(cr, colours::kObstacle);
  cairo_set_line_width(cr, 4.0);
  cairo_stroke(cr);
}
void swatch_unknown(cairo_t* cr, Rect b) {
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  fill_unknown(cr, b);
  cairo_new_path(cr);
}

void legend(cairo_t* cr, Rect r, const OverlayInputs& in, const PolarScale& s) {
  const SectorScan& scan = *in.scan;
  set_font(cr, kLabelSize);
  double x = r.x;
  const double y = r.y + 6.0;
  struct Key {
    void (*swatch)(cairo_t*, Rect);
    const char* name;
  };
  static constexpr Key kKeys[] = {{swatch_free, "free"},
                                  {swatch_obstacle, "obstacle (free up to it)"},
                                  {swatch_unknown, "unknown"}};
  for (const Key& k : kKeys) {
    k.swatch(cr, {x, y, 24.0, 14.0});
    set_colour(cr, colours::kText);
    text(cr, x + 30.0, y + 12.0, k.name);
    x += 30.0 + text_width(cr, k.name) + 22.0;
  }
  const std::optional<NearestObstacle> n = nearest_obstacle(scan);
  set_font(cr, kLabelSize + 2.0, Weight::kBold);
  set_colour(cr, n ? colours::kObstacle : colours::kText);
  const std::string nearest = n ? "nearest obstacle " + metres_text(n->range_m) + " at " +
                                      bearing_text(n->bearing_deg) +
                                      (in.footprint.count > 0 ? " (clearance)" : "")
                                : "no obstacle in view";
  text(cr, r.x, y + 40.0, fit_text(cr, nearest, r.w));
  const SectorCounts c = count_sectors(scan);
  char line[192];
  std::snprintf(line, sizeof line,
                "%d sectors of %g\u00b0: %d free, %d obstacle, %d unknown; rings every %g m",
                scan.count, static_cast<double>(scan.angle_increment_rad) * 180.0 / kPi, c.free,
                c.obstacle, c.unknown, s.ring_step_m);
  set_font(cr, kLabelSize);
  set_colour(cr, colours::kMutedText);
  text(cr, r.x, y + 62.0, fit_text(cr, line, r.w));
  if (in.footprint.count > 0) {
    text(cr, r.x, y + 80.0,
         fit_text(cr, "ranges are clearances from the footprint (blue outline)", r.w));
  }
}

}  // namespace

Status draw_polar_panel(cairo_t* cr, Rect r, const OverlayInputs& in, OverlayGeometry* geometry) {
  cairo_save(cr);
  panel_title(cr, r, "free space seen from above (robot at the centre)");
  const Rect area{r.x, r.y + kTitleHeight, r.w, r.h - kTitleHeight - kLegendH};
  const PolarScale s = polar_scale(*in.scan, in.footprint);
  const double rim = std::floor(std::min(area.w, area.h) / 2.0 - kLabelMargin);
  Plot p;
  p.cx = std::round(area.x + area.w / 2.0);
  p.cy = std::round(area.y + area.h / 2.0 + 8.0);  // the forward arrow takes room at the top
  p.ppm = rim / s.radius_m;
  p.radius_m = s.radius_m;

  cairo_arc(cr, p.cx, p.cy, rim, 0, 2 * kPi);
  cairo_set_source_rgb(cr, 0.965, 0.965, 0.97);
  cairo_fill(cr);
  fill_sectors(cr, p, in);
  rings(cr, p, s);
  obstacle_outline(cr, p, in);  // over the rings: an obstacle on the rim must stay red
  labels(cr, p, s);
  robot(cr, p, in.footprint);
  if (const std::optional<NearestObstacle> n = nearest_obstacle(*in.scan)) {
    nearest_marker(cr, p, in, *n);
  }
  legend(cr, {r.x, area.bottom(), r.w, kLegendH}, in, s);
  cairo_restore(cr);

  geometry->plot_centre_x = p.cx;
  geometry->plot_centre_y = p.cy;
  geometry->plot_radius_px = rim;
  geometry->plot_radius_m = s.radius_m;
  geometry->ring_step_m = s.ring_step_m;
  return check(cr, "polar plot");
}

}  // namespace panonav::app::draw
