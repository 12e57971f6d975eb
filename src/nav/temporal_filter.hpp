// SPDX-License-Identifier: Apache-2.0
// Smoothing of a scan across frames that can only delay opening space, never delay closing it:
// a range that shrinks is taken at once, a range that grows moves towards the new value by a
// fraction alpha per frame, and an unknown sector stays unknown (old evidence is never held).
#pragma once

#include "panonav/sectors.hpp"

namespace panonav::nav {

// Filters `scan` in place against the previous filtered scan `prev`; `prev` with another
// sector count than `scan` (or none: count 0) leaves `scan` as it is. alpha in (0, 1]; 1 is no
// smoothing.
void apply_temporal_filter(float alpha, const SectorScan& prev, SectorScan& scan);

}  // namespace panonav::nav
