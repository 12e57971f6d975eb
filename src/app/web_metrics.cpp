// SPDX-License-Identifier: Apache-2.0
#include "app/web_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "panonav_can.h"

namespace panonav::app {
namespace {

void line(std::string& out, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void line(std::string& out, const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  if (n > 0) out.append(buf, static_cast<std::size_t>(std::min<int>(n, sizeof buf - 1)));
  out += '\n';
}

void counter(std::string& out, const char* name, const char* help, std::uint64_t v) {
  line(out, "# HELP panonav_%s %s", name, help);
  line(out, "# TYPE panonav_%s counter", name);
  line(out, "panonav_%s %llu", name, static_cast<unsigned long long>(v));
}

// Backslash, double quote and newline are the characters a label value must escape.
std::string label(const std::string& v) {
  std::string s;
  for (char c : v) {
    if (c == '\\' || c == '"') {
      s += '\\';
      s += c;
    } else if (c == '\n') {
      s += "\\n";
    } else {
      s += c;
    }
  }
  return s;
}

}  // namespace

void write_metrics(const PipelineStats& s, const LatencyHistogram::Snapshot& latency,
                   const BuildInfo& build, std::string& out) {
  line(out, "# HELP panonav_build_info The program and model this daemon runs.");
  line(out, "# TYPE panonav_build_info gauge");
  line(out, "panonav_build_info{version=\"%s\",model=\"%s\",isa=\"%s\",precision=\"%s\"} 1",
       label(build.version).c_str(), label(build.model).c_str(), label(build.isa).c_str(),
       label(build.precision).c_str());
  counter(out, "frames_captured_total", "Frames the camera delivered.", s.frames_captured);
  counter(out, "frames_inferred_total", "Frames run through the network and free space.",
          s.frames_inferred);
  counter(out, "frames_dropped_total",
          "Frames never inferred: skipped by the camera backend or replaced by a newer one.",
          s.camera_dropped + s.overwritten);
  counter(out, "bad_frames_total", "Frames the preprocessor refused (corrupt, short).",
          s.bad_frames);
  counter(out, "camera_timeouts_total", "Waits for a frame that timed out.", s.camera_timeouts);
  counter(out, "camera_errors_total", "Camera failures other than timeouts.", s.camera_errors);
  counter(out, "inference_errors_total", "Engine or free-space failures.", s.inference_errors);
  counter(out, "scans_sent_total", "Sector scans sent on CAN, fail-safe ones included.",
          s.scans_sent);
  counter(out, "failsafe_scans_total", "Scans sent with every sector unknown during a fault.",
          s.failsafe_scans);
  counter(out, "status_sent_total", "Heartbeats sent on CAN.", s.status_sent);
  counter(out, "can_errors_total", "CAN sends that failed.", s.can_errors);

  line(out, "# HELP panonav_fault Health bits now set (1) or clear (0), as in the heartbeat.");
  line(out, "# TYPE panonav_fault gauge");
  const struct {
    const char* name;
    std::uint8_t bit;
  } faults[] = {{"camera", PANONAV_CAN_HEALTH_CAMERA},
                {"inference", PANONAV_CAN_HEALTH_INFERENCE},
                {"latency", PANONAV_CAN_HEALTH_LATENCY},
                {"degraded_model", PANONAV_CAN_HEALTH_DEGRADED_MODEL},
                {"bus", PANONAV_CAN_HEALTH_BUS}};
  for (const auto& f : faults) {
    line(out, "panonav_fault{kind=\"%s\"} %d", f.name, (s.faults & f.bit) != 0 ? 1 : 0);
  }
  if (std::isfinite(s.depth_scale)) {
    line(out, "# HELP panonav_depth_scale The factor free space fitted to the network's depth.");
    line(out, "# TYPE panonav_depth_scale gauge");
    line(out, "panonav_depth_scale %.6g", s.depth_scale);
  }

  line(out, "# HELP panonav_latency_seconds Camera-to-CAN latency of each scan.");
  line(out, "# TYPE panonav_latency_seconds histogram");
  std::uint64_t cumulative = 0;
  int bin = 0;
  for (double le : kLatencyBucketsS) {
    while (bin < LatencyHistogram::kBins &&
           LatencyHistogram::upper_edge_ms(bin) <= le * 1000.0 + 1e-9) {
      cumulative += latency.bins[static_cast<std::size_t>(bin)];
      ++bin;
    }
    line(out, "panonav_latency_seconds_bucket{le=\"%g\"} %llu", le,
         static_cast<unsigned long long>(cumulative));
  }
  line(out, "panonav_latency_seconds_bucket{le=\"+Inf\"} %llu",
       static_cast<unsigned long long>(latency.count));
  line(out, "panonav_latency_seconds_sum %.9g", latency.sum_ms * 1e-3);
  line(out, "panonav_latency_seconds_count %llu", static_cast<unsigned long long>(latency.count));
}

}  // namespace panonav::app
