// SPDX-License-Identifier: Apache-2.0
// What `panonav sectors` prints: the scan with FreeSpace's diagnostics (docs/SECTORS.md,
// "Diagnostics"), as JSON or as a table with a one-line summary of the depth scale and the
// mount check.
#pragma once

#include <cstdio>

#include "nav/free_space_diagnostics.hpp"
#include "panonav/sectors.hpp"

namespace panonav::app {

// {"sectors": [{"angle_deg", "range_m", "state", "source", "boundary_m", "floor_open",
// "depth_obstacle_m"}, ...], "diagnostics": {...}}; NaN (no value) is null.
void print_sectors_json(const SectorScan& scan, const nav::FreeSpaceDiagnostics& diag);
// The same document on `out`, with `extra_fields` ("\"key\": value, " pairs, or "") first.
void write_sectors_json(std::FILE* out, const SectorScan& scan,
                        const nav::FreeSpaceDiagnostics& diag, const char* extra_fields);

void print_sectors_table(const SectorScan& scan, const nav::FreeSpaceDiagnostics& diag);

}  // namespace panonav::app
