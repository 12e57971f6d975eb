// SPDX-License-Identifier: Apache-2.0
// The daemon's counters in the Prometheus text exposition format (version 0.0.4), for the live
// view's /metrics: what a fleet dashboard scrapes. Names follow Prometheus conventions: a
// panonav_ prefix, _total on counters, base units (seconds).
#pragma once

#include <string>

#include "app/latency_histogram.hpp"
#include "app/pipeline.hpp"

namespace panonav::app {

struct BuildInfo {
  std::string version;
  std::string model;  // the weight file's path
  std::string isa;
  std::string precision;
};

// Appends the whole exposition to `out`. Label values are escaped as the format requires.
void write_metrics(const PipelineStats& stats, const LatencyHistogram::Snapshot& latency,
                   const BuildInfo& build, std::string& out);

// The upper bounds of the exported latency buckets, in seconds (a subset of the histogram's own
// bin edges, so every bucket's count is exact).
inline constexpr double kLatencyBucketsS[] = {0.005, 0.01, 0.02, 0.03, 0.05, 0.075, 0.1,
                                              0.15,  0.2,  0.3,  0.5,  1.0,  2.0};

}  // namespace panonav::app
