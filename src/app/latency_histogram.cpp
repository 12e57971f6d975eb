// SPDX-License-Identifier: Apache-2.0
#include "app/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace panonav::app {

int LatencyHistogram::bin_of(double ms) {
  if (!(ms > 0.0)) return 0;
  if (ms < 50.0) return std::min(kFineBins - 1, static_cast<int>(ms * 10.0));
  if (ms < 2000.0)
    return std::min(kFineBins + kCoarseBins - 1, kFineBins + static_cast<int>(ms - 50.0));
  return kBins - 1;
}

double LatencyHistogram::upper_edge_ms(int bin) {
  if (bin < kFineBins) return (bin + 1) * 0.1;
  if (bin < kFineBins + kCoarseBins) return 50.0 + (bin - kFineBins + 1);
  return INFINITY;
}

void LatencyHistogram::add(std::int64_t latency_ns) {
  const auto ns = static_cast<std::uint64_t>(std::max<std::int64_t>(latency_ns, 0));
  bins_[static_cast<std::size_t>(bin_of(static_cast<double>(ns) * 1e-6))].fetch_add(
      1, std::memory_order_relaxed);
  sum_ns_.fetch_add(ns, std::memory_order_relaxed);
  std::uint64_t seen = max_ns_.load(std::memory_order_relaxed);
  while (ns > seen && !max_ns_.compare_exchange_weak(seen, ns, std::memory_order_relaxed)) {
  }
}

void LatencyHistogram::snapshot(Snapshot* out) const {
  out->count = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    out->bins[i] = bins_[i].load(std::memory_order_relaxed);
    out->count += out->bins[i];
  }
  out->max_ms = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) * 1e-6;
  out->sum_ms = static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) * 1e-6;
}

double LatencyHistogram::Snapshot::percentile_ms(double p) const {
  if (count == 0) return 0.0;
  // The smallest bin whose cumulative count reaches ceil(p% of the samples).
  const auto rank = static_cast<std::uint64_t>(std::ceil(p / 100.0 * static_cast<double>(count)));
  const std::uint64_t need = std::max<std::uint64_t>(rank, 1);
  std::uint64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins[static_cast<std::size_t>(i)];
    if (seen >= need) return std::min(upper_edge_ms(i), std::max(max_ms, 0.1));
  }
  return max_ms;
}

LatencyHistogram::Snapshot LatencyHistogram::Snapshot::diff(const Snapshot& earlier) const {
  Snapshot d;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    d.bins[i] = bins[i] - earlier.bins[i];
    d.count += d.bins[i];
  }
  d.sum_ms = sum_ms - earlier.sum_ms;
  // The interval's own maximum to a bin's resolution (the exact one is known only overall).
  d.max_ms = 0;
  for (int i = kBins - 1; i >= 0; --i) {
    if (d.bins[static_cast<std::size_t>(i)] != 0) {
      d.max_ms = std::min(upper_edge_ms(i), max_ms);
      break;
    }
  }
  return d;
}

}  // namespace panonav::app
