// SPDX-License-Identifier: Apache-2.0
// The daemon's live view (docs/CONFIG.md "web", docs/USER_GUIDE.md "Watching the daemon"): an
// HTTP server on its own threads that shows what the robot sees. Endpoints:
//   /              a page with the live overlay and the sector table
//   /overlay.jpg   the newest overlay           /stream.mjpg   the overlays as multipart MJPEG
//   /sectors.json  the newest scan (the fields of `panonav sectors --json`, plus sequence and
//                  camera timestamp)            /metrics       Prometheus text   /healthz
// It never slows the control path: the pipeline only offers results to a ViewTap; overlays are
// rendered and JPEG-encoded here, at most max_fps and only while a client has asked for one in
// the last few seconds. Every socket has read and write timeouts, the worker pool is fixed and
// its queue bounded, and the streams are capped, so a stalled or hostile client ties up at most
// one worker for a timeout and never memory or the pipeline.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "app/daemon_config.hpp"
#include "app/latency_histogram.hpp"
#include "app/pipeline.hpp"
#include "app/view_tap.hpp"
#include "app/web_metrics.hpp"
#include "panonav/image.hpp"

namespace panonav::app {

struct WebSources {
  ViewTap* tap = nullptr;
  std::function<PipelineStats()> stats;
  std::function<void(LatencyHistogram::Snapshot*)> latency;
  std::function<bool()> alive;  // a scan went out within the stall time
  BuildInfo build;
  // Draws the overlay of a frame that has pixels (app/overlay_renderer.hpp).
  std::function<Status(const ViewFrame&, RgbImage&)> render;
};

struct WebLimits {
  int workers = 6;  // request threads
  // Accepted connections waiting for a worker (a few bytes each); beyond, the accepting thread
  // serves one itself and accepts nothing meanwhile, so the rest wait in the kernel's backlog.
  int max_queued = 64;
  int max_streams = 2;         // concurrent /stream.mjpg clients; more get 503
  int timeout_ms = 2000;       // per read or write on a socket
  int overlay_idle_ms = 3000;  // overlays stop this long after the last client asked for one
};

class WebView {
 public:
  // Binds config.host:config.port (port 0: any free port, for tests) and starts the server
  // and renderer threads. Errors name the address (in use, not permitted, not resolvable).
  static Result<std::unique_ptr<WebView>> start(const WebConfig& config, WebSources sources,
                                                WebLimits limits = {});
  ~WebView();
  WebView(const WebView&) = delete;
  WebView& operator=(const WebView&) = delete;

  // Stops the threads; idempotent (the destructor calls it).
  void stop();
  int port() const;
  // "http://127.0.0.1:8080/" (the token not included).
  std::string url() const;

 private:
  struct State;
  explicit WebView(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace panonav::app
