// SPDX-License-Identifier: Apache-2.0
// The overlay's panels, one source file each; overlay_renderer.cpp lays them out. Each draws
// inside its rectangle only and leaves the context's state as it found it.
#pragma once

#include "app/overlay_cairo.hpp"
#include "app/overlay_renderer.hpp"

namespace panonav::app::draw {

// Heights shared so that neighbouring panels line up.
inline constexpr double kTitleSize = 16.0;
inline constexpr double kLabelSize = 13.0;
inline constexpr double kTitleHeight = 24.0;

// A panel's title at its top left.
void panel_title(cairo_t* cr, Rect r, const std::string& title);

// The network input with the class colours blended over it, bearings under it, and the legend
// of the classes present to its right. `image` is where the picture itself went.
Status draw_panorama_panel(cairo_t* cr, Rect r, const OverlayInputs& in, Rect* image);

// The depth map over the scene's range, with its colour bar to the right; `image_w` makes it
// as wide as the panorama above it.
Status draw_depth_panel(cairo_t* cr, Rect r, double image_w, const OverlayInputs& in,
                        OverlayGeometry* geometry);

// The scan from above with rings, bearings, the robot, the nearest obstacle and a legend.
Status draw_polar_panel(cairo_t* cr, Rect r, const OverlayInputs& in, OverlayGeometry* geometry);

// The band across the top: frame, time, latency, model, depth scale.
void draw_caption(cairo_t* cr, Rect r, const OverlayInputs& in);

}  // namespace panonav::app::draw
