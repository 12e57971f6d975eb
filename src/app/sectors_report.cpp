// SPDX-License-Identifier: Apache-2.0
#include "app/sectors_report.hpp"

#include <cmath>
#include <cstdio>

namespace panonav::app {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// JSON has no NaN or infinity: a missing value is null (the caller says what infinity means).
void number(std::FILE* out, const char* key, double v, double factor = 1.0) {
  if (std::isfinite(v)) {
    std::fprintf(out, "\"%s\": %.6g", key, v * factor);
  } else {
    std::fprintf(out, "\"%s\": null", key);
  }
}

void print_mount(std::FILE* out, const nav::MountHealth& m) {
  std::fprintf(out, "\"mount\": {\"fitted\": %s, \"points\": %d, ", m.fitted ? "true" : "false",
               m.points);
  number(out, "roll_deg", m.roll_rad, kRadToDeg);
  std::fprintf(out, ", ");
  number(out, "pitch_deg", m.pitch_rad, kRadToDeg);
  std::fprintf(out, ", ");
  number(out, "height_m", m.height_m);
  std::fprintf(out, ", ");
  number(out, "plane_rms_m", m.plane_rms_m);
  std::fprintf(out, ", \"disagrees\": %s, \"suspect_frames\": %d, \"mount_suspect\": %s}",
               m.disagrees ? "true" : "false", m.suspect_frames,
               m.mount_suspect ? "true" : "false");
}

}  // namespace

void write_sectors_json(std::FILE* out, const SectorScan& scan,
                        const nav::FreeSpaceDiagnostics& diag, const char* extra_fields) {
  std::fprintf(out, "{%s\"sectors\": [", extra_fields);
  for (int i = 0; i < scan.count; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const Sector& s = scan.sectors[u];
    std::fprintf(out, "%s\n  {\"angle_deg\": %.4f, \"range_m\": ", i == 0 ? "" : ",",
                 scan.centre_angle_rad(i) * kRadToDeg);
    if (s.state == SectorState::kUnknown) {
      std::fprintf(out, "null");
    } else {
      std::fprintf(out, "%.4f", s.range_m);
    }
    std::fprintf(out, ", \"state\": \"%s\"", sector_state_name(s.state));
    if (i < diag.sectors) {
      const float boundary = diag.boundary_m[u];
      std::fprintf(out, ", \"source\": \"%s\", ", nav::sector_source_name(diag.source[u]));
      number(out, "boundary_m", boundary);
      // +inf: the floor reaches the horizon, which null alone would not tell from no boundary.
      std::fprintf(out, ", \"floor_open\": %s, ", std::isinf(boundary) ? "true" : "false");
      number(out, "depth_obstacle_m", diag.depth_obstacle_m[u]);
    }
    std::fprintf(out, "}");
  }
  std::fprintf(out, "\n],\n\"diagnostics\": {");
  number(out, "depth_scale", diag.depth_scale);
  std::fprintf(out, ", ");
  number(out, "depth_scale_raw", diag.depth_scale_raw);
  std::fprintf(out, ", ");
  number(out, "scale_residual", diag.scale_residual);
  std::fprintf(out, ", \"scale_pixels\": %d, ", diag.scale_pixels);
  print_mount(out, diag.mount);
  std::fprintf(out, "}}\n");
}

void print_sectors_json(const SectorScan& scan, const nav::FreeSpaceDiagnostics& diag) {
  write_sectors_json(stdout, scan, diag, "");
}

void print_sectors_table(const SectorScan& scan, const nav::FreeSpaceDiagnostics& diag) {
  std::printf("%-9s %-9s %s\n", "angle_deg", "range_m", "state");
  for (int i = 0; i < scan.count; ++i) {
    const Sector& s = scan.sectors[static_cast<std::size_t>(i)];
    std::printf("%9.2f %9.3f %s\n", scan.centre_angle_rad(i) * kRadToDeg, s.range_m,
                sector_state_name(s.state));
  }
  const nav::MountHealth& m = diag.mount;
  std::printf("depth scale %.3f (fit %.3f over %d floor samples); mount check: ", diag.depth_scale,
              diag.depth_scale_raw, diag.scale_pixels);
  if (m.fitted) {
    std::printf("roll %.1f deg, pitch %.1f deg%s\n", m.roll_rad * kRadToDeg,
                m.pitch_rad * kRadToDeg, m.disagrees ? ", off the configured mount" : ", ok");
  } else {
    std::printf("no floor fit\n");
  }
}

}  // namespace panonav::app
