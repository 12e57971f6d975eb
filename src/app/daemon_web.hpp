// SPDX-License-Identifier: Apache-2.0
// The daemon's live view wired to its pipeline: the sources WebView reads, the overlay drawn
// for it, and what the start-up line says.
#pragma once

#include <memory>
#include <string>

#include "app/daemon_config.hpp"
#include "app/pipeline.hpp"
#include "app/view_tap.hpp"
#include "app/web_view.hpp"
#include "panonav/engine.hpp"

namespace panonav::app {

// `pipeline` and `tap` (the one in the pipeline's options) must outlive the view. `version`
// goes into the metrics' build info.
Result<std::unique_ptr<WebView>> start_daemon_web_view(const DaemonConfig& config,
                                                       const Engine& engine,
                                                       const Pipeline& pipeline, ViewTap& tap,
                                                       const std::string& version);

}  // namespace panonav::app
