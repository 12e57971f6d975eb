// SPDX-License-Identifier: Apache-2.0
#include "app/overlay_cairo.hpp"

#include <cstddef>
#include <string>

namespace panonav::app::draw {

Result<Surface> make_surface(int width, int height) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS) {
    return internal_error("cairo: cannot make a " + std::to_string(width) + "x" +
                          std::to_string(height) +
                          " surface: " + cairo_status_to_string(cairo_surface_status(s.get())));
  }
  return s;
}

Result<Context> make_context(cairo_surface_t* surface) {
  Context cr(cairo_create(surface));
  PANONAV_RETURN_IF_ERROR(check(cr.get(), "context"));
  return cr;
}

Status check(cairo_t* cr, const char* what) {
  const cairo_status_t s = cairo_status(cr);
  if (s == CAIRO_STATUS_SUCCESS) return Status::ok();
  return internal_error(std::string("cairo: ") + what + ": " + cairo_status_to_string(s));
}

void set_colour(cairo_t* cr, Colour c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void set_font(cairo_t* cr, double size_px, Weight weight) {
  cairo_select_font_face(
      cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
      weight == Weight::kBold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

namespace {

double start_x(cairo_t* cr, double x, const std::string& s, Align align) {
  switch (align) {
    case Align::kLeft:
      return x;
    case Align::kCentre:
      return x - text_width(cr, s) / 2.0;
    case Align::kRight:
      return x - text_width(cr, s);
  }
  return x;
}

}  // namespace

void text(cairo_t* cr, double x, double y, const std::string& s, Align align) {
  cairo_move_to(cr, start_x(cr, x, s, align), y);
  cairo_show_text(cr, s.c_str());
}

void boxed_text(cairo_t* cr, double x, double y, const std::string& s, Align align) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  const double x0 = start_x(cr, x, s, align);
  cairo_save(cr);
  cairo_rectangle(cr, x0 + e.x_bearing - 2.0, y + e.y_bearing - 2.0, e.width + 4.0, e.height + 4.0);
  set_colour(cr, colours::kBackground, 0.85);
  cairo_fill(cr);
  cairo_restore(cr);
  text(cr, x, y, s, align);
}

std::string fit_text(cairo_t* cr, const std::string& s, double max_w) {
  if (text_width(cr, s) <= max_w) return s;
  // Cut on UTF-8 character boundaries only, so that a shortened name is still valid text.
  auto is_start = [&](std::size_t i) { return (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80; };
  std::size_t head = s.size() / 2, tail = s.size() / 2;
  while (head > 0) {
    while (head > 0 && !is_start(head)) --head;
    while (tail < s.size() && !is_start(tail)) ++tail;
    const std::string t = s.substr(0, head) + "\u2026" + s.substr(tail);
    if (text_width(cr, t) <= max_w) return t;
    --head;
    ++tail;
  }
  return "\u2026";
}

void paint_scaled(cairo_t* cr, cairo_surface_t* source, Rect dst, bool crisp, double alpha) {
  const int w = cairo_image_surface_get_width(source);
  const int h = cairo_image_surface_get_height(source);
  cairo_save(cr);
  cairo_rectangle(cr, dst.x, dst.y, dst.w, dst.h);
  cairo_clip(cr);
  cairo_translate(cr, dst.x, dst.y);
  cairo_scale(cr, dst.w / w, dst.h / h);
  cairo_set_source_surface(cr, source, 0, 0);
  // PAD: the edge pixels extend outwards, so bilinear scaling does not fade the border to black.
  cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
  cairo_pattern_set_filter(cairo_get_source(cr),
                           crisp ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_BILINEAR);
  cairo_paint_with_alpha(cr, alpha);
  cairo_restore(cr);
}

Status surface_to_rgb(cairo_surface_t* surface, RgbImage& out) {
  cairo_surface_flush(surface);
  if (cairo_image_surface_get_format(surface) != CAIRO_FORMAT_RGB24) {
    return internal_error("cairo: the picture is not an RGB24 surface");
  }
  const int w = cairo_image_surface_get_width(surface);
  const int h = cairo_image_surface_get_height(surface);
  PANONAV_ASSIGN_OR_RETURN(RgbImage image, RgbImage::create(w, h));
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < h; ++y) {
    const auto* in =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    std::uint8_t* o = image.data() + static_cast<std::size_t>(y) * image.row_stride();
    for (int x = 0; x < w; ++x, o += 3) {
      o[0] = static_cast<std::uint8_t>(in[x] >> 16);
      o[1] = static_cast<std::uint8_t>(in[x] >> 8);
      o[2] = static_cast<std::uint8_t>(in[x]);
    }
  }
  out = std::move(image);
  return Status::ok();
}

}  // namespace panonav::app::draw
