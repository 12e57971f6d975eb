// SPDX-License-Identifier: Apache-2.0
// The latency of each replayed frame over the run (OUTDIR/latency.png of `panonav replay`), with
// the run's p50 and p99 as lines, so that a slow start, a periodic stall or a drift shows
// where a percentile would hide it.
#pragma once

#include <span>

#include "panonav/image.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

inline constexpr int kLatencyPlotWidth = 960;
inline constexpr int kLatencyPlotHeight = 360;

// latency_ms[i]: frame i's latency; negative for a frame that was not measured (skipped), which
// leaves a gap. p50_ms and p99_ms as the replay reports them. `out` becomes kLatencyPlotWidth x
// kLatencyPlotHeight RGB. Unsupported without cairo (overlay_available()).
Status draw_latency_plot(std::span<const double> latency_ms, double p50_ms, double p99_ms,
                         RgbImage& out);

}  // namespace panonav::app
