// SPDX-License-Identifier: Apache-2.0
// The overlay's layout and its checks; the panels draw themselves (overlay_*.cpp).
#include "app/overlay_renderer.hpp"

#include <fontconfig/fontconfig.h>

#include "app/overlay_cairo.hpp"
#include "app/overlay_panels.hpp"

namespace panonav::app {
namespace {

Status check_inputs(const OverlayInputs& in) {
  const InferenceOutputs& o = in.outputs;
  if (o.depth == nullptr || o.labels == nullptr || o.width <= 0 || o.height <= 0) {
    return invalid_argument("overlay: no depth or label map");
  }
  // The camera image may have another size than the maps: each is scaled to its panel.
  if (in.rgb.data == nullptr || in.rgb.width <= 0 || in.rgb.height <= 0 ||
      in.rgb.row_stride < static_cast<std::size_t>(in.rgb.width) * 3) {
    return invalid_argument("overlay: no network input image");
  }
  if (in.scan == nullptr || in.scan->count < 1 || in.scan->count > kMaxSectors ||
      !(in.scan->angle_increment_rad > 0.0f)) {
    return invalid_argument("overlay: the scan has no sectors");
  }
  if (in.footprint.count < 0 || in.footprint.count > Footprint::kMaxVertices) {
    return invalid_argument("overlay: footprint with " + std::to_string(in.footprint.count) +
                            " vertices");
  }
  return Status::ok();
}

}  // namespace

namespace draw {

void panel_title(cairo_t* cr, Rect r, const std::string& title) {
  set_font(cr, kTitleSize, Weight::kBold);
  set_colour(cr, colours::kText);
  text(cr, r.x, r.y + kTitleSize, fit_text(cr, title, r.w));
}

}  // namespace draw

bool overlay_available() {
  return true;
}

void release_drawing_caches() {
  // cairo's own caches hold fontconfig patterns: they go first.
  cairo_debug_reset_static_data();
  FcFini();
}

Status draw_overlay(const OverlayInputs& in, RgbImage& out, OverlayGeometry* geometry) {
  PANONAV_RETURN_IF_ERROR(check_inputs(in));
  PANONAV_ASSIGN_OR_RETURN(draw::Surface surface,
                           draw::make_surface(kOverlayWidth, kOverlayHeight));
  PANONAV_ASSIGN_OR_RETURN(draw::Context context, draw::make_context(surface.get()));
  cairo_t* cr = context.get();
  draw::set_colour(cr, draw::colours::kBackground);
  cairo_paint(cr);

  // Two rows of maps on the left (the panorama is twice as wide as high, so two of them stack
  // into the height a square plot takes), the plot on the right.
  constexpr double kMargin = 14.0, kCaptionH = 44.0, kLeftW = 720.0, kGap = 16.0;
  const double top = kCaptionH + 10.0;
  const double row_h = (kOverlayHeight - top - kMargin - kGap / 2) / 2.0;
  const draw::Rect caption{0, 0, kOverlayWidth, kCaptionH};
  const draw::Rect pano{kMargin, top, kLeftW, row_h};
  const draw::Rect depth{kMargin, top + row_h + kGap / 2, kLeftW, row_h};
  const double plot_x = kMargin + kLeftW + kGap;
  const draw::Rect plot{plot_x, top, kOverlayWidth - plot_x - kMargin,
                        kOverlayHeight - top - kMargin};

  OverlayGeometry g;
  draw::draw_caption(cr, caption, in);
  draw::Rect image;
  PANONAV_RETURN_IF_ERROR(draw::draw_panorama_panel(cr, pano, in, &image));
  PANONAV_RETURN_IF_ERROR(draw::draw_depth_panel(cr, depth, image.w, in, &g));
  PANONAV_RETURN_IF_ERROR(draw::draw_polar_panel(cr, plot, in, &g));
  PANONAV_RETURN_IF_ERROR(draw::check(cr, "overlay"));
  PANONAV_RETURN_IF_ERROR(draw::surface_to_rgb(surface.get(), out));
  if (geometry != nullptr) *geometry = g;
  return Status::ok();
}

}  // namespace panonav::app
