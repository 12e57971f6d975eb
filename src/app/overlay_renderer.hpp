// SPDX-License-Identifier: Apache-2.0
// The picture of one frame that `panonav replay` writes (OUTDIR/NNNNNN_overlay.png), drawn with
// cairo so that it carries its own legends and units and is read without the docs at hand:
//
//   +------------------------------------------------------------------+
//   | caption: frame, time, latency, model, depth scale                |
//   +----------------------------------+-------+-----------------------+
//   | camera, semantic colours blended | class | free space from above |
//   | (bearings along the bottom)      | legend| (robot facing up,     |
//   +----------------------------------+-------+  rings in metres,     |
//   | depth, colour map over the scene | colour|  nearest obstacle,    |
//   | range                            | bar   |  legend)              |
//   +----------------------------------+-------+-----------------------+
//
// Always kOverlayWidth x kOverlayHeight, whatever the model's size: the panels scale the
// network's maps, and text stays legible at the small models' 256 x 128 as at 512 x 256.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "panonav/engine.hpp"
#include "panonav/free_space.hpp"
#include "panonav/image.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

inline constexpr int kOverlayWidth = 1280;
inline constexpr int kOverlayHeight = 720;

struct OverlayCaption {
  std::string frame_name;  // the input file's name, as the replay prints it
  std::size_t index = 0;
  std::uint64_t timestamp_ns = 0;
  double latency_ms = -1.0;  // negative: not measured
  std::string model_name;
};

struct OverlayInputs {
  // The network input, H x W x 3 floats in [0, 1]; its outputs (depth, labels) at the same size.
  FloatImageView rgb;
  InferenceOutputs outputs;
  const SectorScan* scan = nullptr;
  // The free-space estimator's diagnostics: the depth panel shows depth times its depth_scale,
  // which is what the sectors used. Null: raw network depth.
  const FreeSpaceDiagnostics* diagnostics = nullptr;
  // The model's class names by label (docs/FREDSNET.md order for the published model); labels
  // past the end are called "class N".
  std::span<const std::string> class_names;
  Footprint footprint;  // as configured; the scan's ranges are then clearances
  OverlayCaption caption;
};

// Where the overlay put what a reader of it may check: the polar plot's centre and rim, in
// output pixels, with the rim's range in metres, and the depth colour bar's ends.
struct OverlayGeometry {
  double plot_centre_x = 0, plot_centre_y = 0, plot_radius_px = 0;
  double plot_radius_m = 0, ring_step_m = 0;
  float depth_lo_m = 0, depth_hi_m = 0;
};

// False when this build has no cairo (PANONAV_WITH_CAIRO=OFF): draw_overlay and
// draw_latency_plot then return Unsupported.
bool overlay_available();

// Draws the frame into `out`, which becomes kOverlayWidth x kOverlayHeight 8-bit RGB.
// InvalidArgument for missing or inconsistent inputs (no scan, maps of another size than the
// input, a scan with no sectors); Internal if cairo fails.
Status draw_overlay(const OverlayInputs& in, RgbImage& out, OverlayGeometry* geometry = nullptr);

// Frees what cairo and fontconfig keep for the whole process (font faces, the font
// configuration), which they never free on their own, so that a leak checker (the sanitised
// test runs) reports only what panonav leaks. Once, after the last drawing; harmless without any.
void release_drawing_caches();

}  // namespace panonav::app
