// SPDX-License-Identifier: Apache-2.0
// The scales of the replay overlay, chosen from the frame so that its numbers are round and its
// picture fills the space: the polar plot's range rings and the depth colour bar. Plain
// arithmetic, no drawing, so that the tests check it against hand-computed values.
#pragma once

#include "panonav/free_space.hpp"
#include "panonav/image.hpp"
#include "panonav/sectors.hpp"

namespace panonav::app {

// At most this many range rings: more than five circles stop being read as distances.
inline constexpr int kMaxRangeRings = 5;

// The ring spacing for a plot that must reach `farthest_m`: the smallest of 0.5, 1, 2, 5, 10,
// 20, 50, ... m with at most kMaxRangeRings rings out to farthest_m. Non-positive or non-finite
// input gives 0.5 (a plot of a scan that knows nothing still has a scale).
double nice_ring_step(double farthest_m);

// The smallest step of 0.001, 0.002, 0.005, 0.01, ... that divides [0, span] into at most
// `max_intervals` (a chart axis from zero). Non-positive span gives 1.
double nice_axis_step(double span, int max_intervals);

struct PolarScale {
  double ring_step_m = 0.5;
  int rings = 1;
  double radius_m = 0.5;  // rings * ring_step_m: the plot's rim
};

// How far from the robot's centre sector i's range lies. With a footprint the scan reports
// clearance, so the footprint's extent within the sector is added back.
double sector_radius_m(const SectorScan& scan, const Footprint& footprint, int i);

// The rings for a scan: the farthest free or obstacle sector (unknown ones have no range) fits.
PolarScale polar_scale(const SectorScan& scan, const Footprint& footprint);

struct DepthBar {
  float lo_m = 0.0f, hi_m = 1.0f;  // the colour map's ends, multiples of tick_m
  float tick_m = 0.5f;
  int valid_pixels = 0;  // depth > 0 and finite
};

// The colour bar for a depth map times `scale` (the floor-fitted scale, 1 for raw depth): the
// 2nd..98th percentile of valid depth, widened to the nearest multiples of a 1-2-5 tick with at
// most six intervals, so that one far window or a speckle of near pixels does not wash out
// the room. Without valid depth: 0..1 m.
DepthBar depth_bar_range(DepthView depth, float scale);

}  // namespace panonav::app
