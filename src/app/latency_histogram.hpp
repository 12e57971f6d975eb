// SPDX-License-Identifier: Apache-2.0
// A fixed-size latency histogram that one thread adds to and another reads without a lock:
// 0.1 ms bins up to 50 ms, 1 ms bins up to 2 s, one overflow bin, and the exact maximum. A
// percentile is the upper edge of the bin it falls in, so it is never under-reported and is
// exact to 0.1 ms where a real-time pipeline lives. Bins only ever grow, so a reader that keeps
// an earlier snapshot gets the figures of just the time between (diff()).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace panonav::app {

class LatencyHistogram {
 public:
  static constexpr int kFineBins = 500;                      // 0.1 ms each: [0, 50) ms
  static constexpr int kCoarseBins = 1950;                   // 1 ms each: [50, 2000) ms
  static constexpr int kBins = kFineBins + kCoarseBins + 1;  // + [2000 ms, inf)

  struct Snapshot {
    std::array<std::uint64_t, kBins> bins{};
    std::uint64_t count = 0;
    // Exact over everything added so far; for a diff(), the upper edge of the interval's
    // highest bin (never above the exact maximum).
    double max_ms = 0;
    double sum_ms = 0;  // of every latency added (a Prometheus histogram's _sum)

    // The p-th percentile (0 < p <= 100) in ms, 0 with no samples.
    double percentile_ms(double p) const;
    // What was added between `earlier` and this snapshot.
    Snapshot diff(const Snapshot& earlier) const;
  };

  // Adds one latency in nanoseconds (negative counts as 0). Wait-free; allocates nothing.
  void add(std::int64_t latency_ns);
  // Copies the counters (each one atomically; together as of roughly the same moment).
  void snapshot(Snapshot* out) const;

  // The bin of a latency and the upper edge of a bin, both in ms.
  static int bin_of(double ms);
  static double upper_edge_ms(int bin);

 private:
  std::array<std::atomic<std::uint64_t>, kBins> bins_{};
  std::atomic<std::uint64_t> max_ns_{0};
  std::atomic<std::uint64_t> sum_ns_{0};
};

}  // namespace panonav::app
