// SPDX-License-Identifier: Apache-2.0
#include "nav/temporal_filter.hpp"

namespace panonav::nav {

void apply_temporal_filter(float alpha, const SectorScan& prev, SectorScan& scan) {
  if (prev.count != scan.count) return;
  for (int i = 0; i < scan.count; ++i) {
    Sector& cur = scan.sectors[static_cast<std::size_t>(i)];
    const Sector& old = prev.sectors[static_cast<std::size_t>(i)];
    if (cur.state == SectorState::kUnknown || old.state == SectorState::kUnknown) continue;
    if (cur.range_m > old.range_m) cur.range_m = old.range_m + alpha * (cur.range_m - old.range_m);
  }
}

}  // namespace panonav::nav
