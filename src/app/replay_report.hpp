// SPDX-License-Identifier: Apache-2.0
// OUTDIR/index.html of `panonav replay`: one page to open after a run, with the run's figures
// as the replay printed them, the latency plot, and every frame's overlay with its numbers.
// Plain HTML and inline CSS, no script: it opens from the folder in any browser, offline.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "app/scan_summary.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

struct ReplayRow {
  std::size_t index = 0;
  std::string name;          // the frame's file name
  std::string skipped;       // why the frame was skipped; empty when it ran
  std::string overlay;       // the overlay's file name in OUTDIR; empty when none was written
  double latency_ms = -1.0;  // negative: not measured
  int sectors = 0;           // 0: no scan
  SectorCounts counts;
  std::optional<NearestObstacle> nearest;
  // The sector error against the scene's ground truth, where it has one.
  std::optional<double> error_median_m, error_mean_m;
};

struct ReplayPage {
  std::string heading;             // the replay's first line (frames, folder, model)
  std::string summary;             // its last line (latency percentiles, sector error)
  std::string latency_plot;        // file name in OUTDIR; empty: none
  std::vector<std::string> notes;  // anything else the replay said about the run
  std::vector<ReplayRow> rows;
};

// `text` with &, <, >, " and ' replaced by entities: safe as element text and as a quoted
// attribute value.
std::string html_escape(std::string_view text);

// A relative file name as a URL path: bytes outside A-Z a-z 0-9 - . _ ~ / percent-encoded, so
// that '#', '?', '%' or a space in a name still reach the file.
std::string url_path_escape(std::string_view name);

// The page, UTF-8. Every name is escaped; its links are relative, so the folder can be moved
// or served as it is.
std::string replay_index_html(const ReplayPage& page);

// OUTDIR/latency.png from the rows' latencies with the run's p50 and p99 (where this build draws:
// overlay_available(); else the page says why there is none), then OUTDIR/index.html, each
// written atomically and never onto one of `inputs` (the files the run read).
Status write_replay_report(const std::string& out_dir, ReplayPage page, double p50_ms,
                           double p99_ms, std::span<const std::string> inputs);

}  // namespace panonav::app
