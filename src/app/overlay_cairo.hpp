// SPDX-License-Identifier: Apache-2.0
// What every panel of the replay's pictures shares on top of cairo: owning handles, one palette
// and one typeface, text placed by its alignment, and the trip from a cairo surface to the
// project's RGB image. Only the drawing sources include this (cairo stays out of the rest).
#pragma once

#include <cairo.h>

#include <cstdint>
#include <memory>
#include <string>

#include "panonav/image.hpp"
#include "panonav/status.hpp"

namespace panonav::app::draw {

struct SurfaceFree {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextFree {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceFree>;
using Context = std::unique_ptr<cairo_t, ContextFree>;

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
};

struct Colour {
  double r = 0, g = 0, b = 0;
};

// One light theme for all pictures: dark text on white, so that the pictures print and sit in
// a web page or a document without a frame around them.
namespace colours {
inline constexpr Colour kBackground{1.0, 1.0, 1.0};
inline constexpr Colour kText{0.12, 0.12, 0.14};
inline constexpr Colour kMutedText{0.38, 0.38, 0.42};
inline constexpr Colour kGrid{0.62, 0.62, 0.66};
inline constexpr Colour kCaptionBand{0.16, 0.19, 0.25};
inline constexpr Colour kCaptionText{1.0, 1.0, 1.0};
// The polar plot's states in the colours of traffic and of maps: free green, obstacle red,
// unknown neutral grey.
inline constexpr Colour kFree{0.18, 0.63, 0.26};
inline constexpr Colour kObstacle{0.84, 0.15, 0.16};
inline constexpr Colour kUnknown{0.55, 0.55, 0.58};
inline constexpr Colour kRobot{0.13, 0.33, 0.75};
}  // namespace colours

// An RGB24 image surface and its context (Internal when cairo cannot make one).
Result<Surface> make_surface(int width, int height);
Result<Context> make_context(cairo_surface_t* surface);
// Internal naming `what` if the context or surface has failed (cairo latches its errors).
Status check(cairo_t* cr, const char* what);

void set_colour(cairo_t* cr, Colour c, double alpha = 1.0);

enum class Weight { kNormal, kBold };
// DejaVu Sans (Debian fonts-dejavu-core) at `size_px`; fontconfig substitutes another sans
// face where it is missing, so the pictures lose their exact look, never their text.
void set_font(cairo_t* cr, double size_px, Weight weight = Weight::kNormal);

double text_width(cairo_t* cr, const std::string& text);

enum class Align { kLeft, kCentre, kRight };
// `text` with its baseline at y and its left end, middle or right end at x.
void text(cairo_t* cr, double x, double y, const std::string& text, Align align = Align::kLeft);
// The same on a white box, for labels drawn over data that lines would otherwise run through.
void boxed_text(cairo_t* cr, double x, double y, const std::string& text,
                Align align = Align::kLeft);
// `text` shortened in the middle with an ellipsis until it is at most max_w wide in the current
// font (the ends of a file name say most).
std::string fit_text(cairo_t* cr, const std::string& text, double max_w);

// An RGB24 surface of width x height whose pixels `put(x, y)` gives as 0xRRGGBB: the network's
// maps brought into cairo as sources (cairo then scales and blends them).
template <typename Put>
Result<Surface> map_surface(int width, int height, Put put) {
  auto s = make_surface(width, height);
  if (!s) return s.status();
  cairo_surface_flush(s->get());
  unsigned char* data = cairo_image_surface_get_data(s->get());
  const int stride = cairo_image_surface_get_stride(s->get());
  for (int y = 0; y < height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width; ++x) row[x] = put(x, y);
  }
  cairo_surface_mark_dirty(s->get());
  return s;
}

inline std::uint32_t pack(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return (std::uint32_t{r} << 16) | (std::uint32_t{g} << 8) | b;
}

// Paints `source` scaled into `dst` (aspect as given), nearest-neighbour when `crisp` (class
// and depth maps: one network pixel stays one block) and bilinear otherwise (the camera image).
void paint_scaled(cairo_t* cr, cairo_surface_t* source, Rect dst, bool crisp, double alpha = 1.0);

// Copies an RGB24 surface into `out` (allocated to its size).
Status surface_to_rgb(cairo_surface_t* surface, RgbImage& out);

}  // namespace panonav::app::draw
