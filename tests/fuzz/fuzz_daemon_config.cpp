// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes as the daemon's YAML configuration
// (src/app/daemon_config.cpp, parse_daemon_config). Beyond "no crash, no sanitizer report, no
// exception out of the parser" it checks the parser's promises: an error names the file; an
// accepted configuration has every value within the range docs/CONFIG.md gives
// (so nothing out of range slips through a spelling the checks did not foresee), passes
// nav::validate, and parses the same again.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "app/daemon_config.hpp"
#include "nav/footprint.hpp"
#include "panonav/sectors.hpp"

namespace {

using panonav::app::DaemonConfig;

void check(bool ok) {
  if (!ok) std::abort();
}

bool in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

void check_ranges(const DaemonConfig& c) {
  check(in(c.camera.width, 16, 16384) && in(c.camera.height, 8, 16384));
  check(in(c.camera.buffers, 2, 32) && in(c.camera.timeout_ms, 1, 60000));
  check(c.camera.fps > 0 && c.camera.fps <= 1000);
  check(!c.camera.device.empty() || c.camera.backend == panonav::CameraBackend::kLibcamera);
  check(!c.model.path.empty() && in(c.model.threads, 1, 256));
  check(c.model.precision == panonav::Precision::kFp32 ||
        c.model.precision == panonav::Precision::kInt8);
  const auto& o = c.free_space;
  check(o.mount_height_m > 0 && o.mount_height_m <= 10);
  const float deg = 3.14159265358979f / 180.0f;
  check(in(o.roll_rad, -180 * deg - 1e-6, 180 * deg + 1e-6));
  check(in(o.pitch_rad, -90 * deg - 1e-6, 90 * deg + 1e-6));
  check(in(o.yaw_rad, -180 * deg - 1e-6, 180 * deg + 1e-6));
  check(in(o.offset_x_m, -10, 10) && in(o.offset_y_m, -10, 10));
  check(in(o.sectors, 1, panonav::kMaxSectors));
  check(in(o.min_obstacle_height_m, 0, 10) && o.robot_height_m > o.min_obstacle_height_m);
  check(o.robot_height_m <= 10 && in(o.floor_tolerance_m, 0, 1));
  check(o.max_range_m > 0 && o.max_range_m <= 163 && in(o.percentile, 0, 50));
  check(in(o.min_valid_pixels, 0, 1 << 24) && in(o.min_obstacle_pixels, 1, 1 << 24));
  check(in(o.min_floor_pixels, 1, 1 << 24));
  check(o.temporal_alpha > 0 && o.temporal_alpha <= 1);
  check(o.floor_label != o.ceiling_label);
  check(o.footprint.count == 0 ||
        (o.footprint.count >= 3 && o.footprint.count <= panonav::nav::Footprint::kMaxVertices));
  for (int i = 0; i < o.footprint.count; ++i) {
    check(in(o.footprint.xy[i][0], -10, 10) && in(o.footprint.xy[i][1], -10, 10));
  }
  check(panonav::nav::validate(o).is_ok());
  check(!c.can.interface.empty() && c.can.interface.size() <= 15);
  check(c.can.backend != panonav::app::CanBackend::kLog || !c.can.log_path.empty());
  check(c.can.base_id <= 0x7FC);
  check(in(c.can.queue_frames, 16, 65536) && in(c.can.tx_timeout_ms, 0, 10000));
  check(c.can.status_hz > 0 && c.can.status_hz <= 1000);
  check(in(c.health.latency_budget_ms, 0, 60000) && in(c.health.stall_ms, 10, 600000));
  check(in(c.logging.stats_period_s, 0, 86400));
  check(in(c.realtime.sched_fifo_priority, 0, 99));
  for (int cpu : c.realtime.cpu_affinity) check(in(cpu, 0, 1023));
}

bool same(const DaemonConfig& a, const DaemonConfig& b) {
  const auto& p = a.free_space;
  const auto& q = b.free_space;
  return a.camera.device == b.camera.device && a.camera.width == b.camera.width &&
         a.camera.fps == b.camera.fps && a.model.path == b.model.path &&
         a.can.base_id == b.can.base_id && a.can.log_path == b.can.log_path &&
         a.health.stall_ms == b.health.stall_ms && p.sectors == q.sectors &&
         p.mount_height_m == q.mount_height_m && p.footprint.count == q.footprint.count &&
         a.realtime.cpu_affinity == b.realtime.cpu_affinity;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // read_daemon_config never hands over more than this.
  if (size > panonav::app::kMaxDaemonConfigBytes) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto r = panonav::app::parse_daemon_config(text, "fuzz.yaml");
  if (!r.is_ok()) {
    const std::string& m = r.status().message();
    check(m.rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  check_ranges(*r);
  auto again = panonav::app::parse_daemon_config(text, "fuzz.yaml");
  check(again.is_ok() && same(*r, *again));
  return 0;
}
