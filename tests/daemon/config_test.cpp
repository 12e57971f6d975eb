// SPDX-License-Identifier: Apache-2.0
// The daemon's YAML configuration: defaults, every key of the shipped example mapped where it
// belongs, and one test per kind of error, each checking that the message names the key's path.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "app/daemon_config.hpp"

namespace panonav::app {
namespace {

std::string error_of(const std::string& yaml) {
  auto r = parse_daemon_config(yaml, "test.yaml");
  EXPECT_FALSE(r.is_ok()) << yaml;
  return r.is_ok() ? "" : r.status().message();
}

TEST(DaemonConfig, EmptyFileGivesEveryDefault) {
  auto c = parse_daemon_config("", "empty.yaml");
  ASSERT_TRUE(c.is_ok()) << c.status().to_string();
  const DaemonConfig d;
  EXPECT_EQ(c->camera.backend, CameraBackend::kV4l2);
  EXPECT_EQ(c->camera.device, "/dev/video0");
  EXPECT_EQ(c->model.path, "models/room-lite.safetensors");
  EXPECT_EQ(c->can.base_id, 0x300u);
  EXPECT_EQ(c->free_space.sectors, nav::FreeSpaceOptions().sectors);
  EXPECT_EQ(c->free_space.mount_height_m, nav::FreeSpaceOptions().mount_height_m);
  EXPECT_EQ(c->logging.stats_period_s, d.logging.stats_period_s);
  EXPECT_TRUE(c->realtime.cpu_affinity.empty());
}

TEST(DaemonConfig, ShippedExampleParsesToItsDefaults) {
  auto c = read_daemon_config(std::string(PANONAV_SOURCE_DIR) + "/config/panonav.yaml");
  ASSERT_TRUE(c.is_ok()) << c.status().to_string();
  // The example documents the defaults: it must say what the code does.
  const DaemonConfig d;
  EXPECT_EQ(c->camera.width, d.camera.width);
  EXPECT_EQ(c->camera.format, d.camera.format);
  EXPECT_EQ(c->camera.timeout_ms, d.camera.timeout_ms);
  EXPECT_EQ(c->model.threads, d.model.threads);
  EXPECT_EQ(c->free_space.percentile, d.free_space.percentile);
  EXPECT_EQ(c->free_space.min_floor_pixels, d.free_space.min_floor_pixels);
  EXPECT_EQ(c->can.status_hz, d.can.status_hz);
  EXPECT_EQ(c->can.tx_timeout_ms, d.can.tx_timeout_ms);
  EXPECT_EQ(c->health.stall_ms, d.health.stall_ms);
}

TEST(DaemonConfig, EverySectionMapsOntoItsSettings) {
  auto c = parse_daemon_config(R"(
camera: {backend: recording, device: /tmp/r.raw, format: nv12, width: 1280, height: 640,
         buffers: 6, timeout_ms: 250, loop: true, pacing: fastest, fps: 15, filter: bicubic}
model: {path: m.safetensors, threads: 3, precision: int8, isa: scalar}
mount: {height_m: 0.42, roll_deg: 1.5, pitch_deg: -2, yaw_deg: 90, offset_x_m: 0.1, offset_y_m: -0.05}
sectors:
  count: 36
  min_obstacle_height_m: 0.08
  robot_height_m: 0.9
  floor_tolerance_m: 0.04
  max_range_m: 6
  percentile: 10
  min_valid_pixels: 30
  min_obstacle_pixels: 4
  min_floor_pixels: 5
  temporal_alpha: 0.5
  floor_label: 9
  ceiling_label: 4
  footprint: [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]
can: {backend: log, interface: can1, log_path: /tmp/x.log, base_id: 0x120, fd: true,
      queue_frames: 256, tx_timeout_ms: 0, status_hz: 20}
health: {latency_budget_ms: 80, stall_ms: 500}
logging: {stats_period_s: 2.5}
realtime: {mlockall: true, sched_fifo_priority: 50, cpu_affinity: [1, 3]}
)",
                               "all.yaml");
  ASSERT_TRUE(c.is_ok()) << c.status().to_string();
  EXPECT_EQ(c->camera.backend, CameraBackend::kRecording);
  EXPECT_EQ(c->camera.format, PixelFormat::kNv12);
  EXPECT_EQ(c->camera.buffers, 6);
  EXPECT_TRUE(c->camera.loop);
  EXPECT_FALSE(c->camera.realtime_pacing);
  EXPECT_EQ(c->camera.filter, vision::PreprocessFilter::kBicubic);
  EXPECT_EQ(c->model.precision, panonav::Precision::kInt8);
  EXPECT_EQ(c->model.isa, panonav::Isa::kScalar);
  const nav::FreeSpaceOptions& o = c->free_space;
  EXPECT_FLOAT_EQ(o.mount_height_m, 0.42f);
  EXPECT_NEAR(o.yaw_rad, std::numbers::pi / 2, 1e-6);  // degrees in the file, radians inside
  EXPECT_NEAR(o.pitch_rad, -2.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_FLOAT_EQ(o.offset_y_m, -0.05f);
  EXPECT_EQ(o.sectors, 36);
  EXPECT_FLOAT_EQ(o.percentile, 10.0f);
  EXPECT_FLOAT_EQ(o.temporal_alpha, 0.5f);
  EXPECT_EQ(o.footprint.count, 4);
  EXPECT_FLOAT_EQ(o.footprint.xy[1][0], -0.3f);
  EXPECT_EQ(c->can.backend, CanBackend::kLog);
  EXPECT_EQ(c->can.base_id, 0x120u);
  EXPECT_TRUE(c->can.fd);
  EXPECT_EQ(c->can.tx_timeout_ms, 0);
  EXPECT_EQ(c->health.latency_budget_ms, 80);
  EXPECT_DOUBLE_EQ(c->logging.stats_period_s, 2.5);
  EXPECT_TRUE(c->realtime.mlockall);
  EXPECT_EQ(c->realtime.sched_fifo_priority, 50);
  EXPECT_EQ(c->realtime.cpu_affinity, (std::vector<int>{1, 3}));
}

TEST(DaemonConfig, NonIntegerNamesTheKeyAndTheValue) {
  EXPECT_EQ(error_of("can:\n  base_id: x\n"),
            "test.yaml: can.base_id: expected an integer 0x0..0x7FC, got \"x\"");
}

TEST(DaemonConfig, IntegerOutOfRange) {
  EXPECT_EQ(error_of("can: {base_id: 0x7FE}"),
            "test.yaml: can.base_id: expected an integer 0x0..0x7FC, got \"0x7FE\"");
  EXPECT_EQ(error_of("sectors: {count: 361}"),
            "test.yaml: sectors.count: expected an integer 1..360, got \"361\"");
  EXPECT_EQ(error_of("camera: {buffers: 1.5}")
                .rfind("test.yaml: camera.buffers: expected an integer 2..32, got \"1.5\"", 0),
            0u);
}

// yaml-cpp (YAML 1.1) and strtoll(..., 0) read a leading zero as octal: "stall_ms: 0100" was
// 64 ms and "09" a confusing refusal. In a safety configuration an ambiguous spelling is refused
// with the key and the reason, never guessed.
TEST(DaemonConfig, IntegersAreDecimalWithoutLeadingZeros) {
  for (const char* v : {"0100", "09", "00", "-010", "0010"}) {
    const std::string e = error_of(std::string("health: {stall_ms: ") + v + "}");
    EXPECT_EQ(e.rfind(std::string("test.yaml: health.stall_ms: expected an integer 10..600000, "
                                  "got \"") +
                          v + "\" (",
                      0),
              0u)
        << e;
    EXPECT_NE(e.find("leading zero"), std::string::npos) << e;
    EXPECT_NE(e.find("octal"), std::string::npos) << e;
  }
  auto ok = parse_daemon_config("health: {stall_ms: 100, latency_budget_ms: 0}", "t.yaml");
  ASSERT_TRUE(ok.is_ok()) << ok.status().to_string();
  EXPECT_EQ(ok->health.stall_ms, 100);
  EXPECT_EQ(ok->health.latency_budget_ms, 0);
  const std::string affinity = error_of("realtime: {cpu_affinity: [1, 02]}");
  EXPECT_EQ(affinity.rfind("test.yaml: realtime.cpu_affinity[1]: expected a CPU number 0..1023, "
                           "got \"02\" (",
                           0),
            0u)
      << affinity;
}

TEST(DaemonConfig, IntegersRefuseOtherSpellings) {
  struct Case {
    const char* value;
    const char* why;  // part of the reason given
  };
  for (const Case& c :
       {Case{"0x10", "hexadecimal"}, Case{"0X10", "hexadecimal"}, Case{"+5", "'+'"},
        Case{"1e3", "digits only"}, Case{"100.0", "digits only"}, Case{"1_000", "digits only"}}) {
    const std::string e = error_of(std::string("health: {stall_ms: ") + c.value + "}");
    EXPECT_EQ(e.rfind(std::string("test.yaml: health.stall_ms: expected an integer 10..600000, "
                                  "got \"") +
                          c.value + "\"",
                      0),
              0u)
        << e;
    EXPECT_NE(e.find(c.why), std::string::npos) << c.value << ": " << e;
  }
}

TEST(DaemonConfig, IntegersBeyondTheirTypeAreRefused) {
  // Beyond long long, beyond int (a wrap would give 1), beyond uint32_t (a wrap would give 0x300).
  EXPECT_EQ(error_of("health: {stall_ms: 99999999999999999999}"),
            "test.yaml: health.stall_ms: expected an integer 10..600000, got "
            "\"99999999999999999999\"");
  EXPECT_EQ(error_of("sectors: {count: 4294967297}"),
            "test.yaml: sectors.count: expected an integer 1..360, got \"4294967297\"");
  EXPECT_EQ(error_of("can: {base_id: 0x100000300}"),
            "test.yaml: can.base_id: expected an integer 0x0..0x7FC, got \"0x100000300\"");
  EXPECT_EQ(error_of("can: {base_id: -1}"),
            "test.yaml: can.base_id: expected an integer 0x0..0x7FC, got \"-1\"");
}

// can.base_id documents hex (CAN IDs are written so); it takes decimal too.
TEST(DaemonConfig, BaseIdTakesHex) {
  for (const auto& [text, want] : {std::pair<const char*, unsigned>{"0x300", 0x300},
                                   {"0X1a0", 0x1A0},
                                   {"768", 768},
                                   {"0", 0},
                                   {"0x7FC", 0x7FC}}) {
    auto c = parse_daemon_config(std::string("can: {base_id: ") + text + "}", "t.yaml");
    ASSERT_TRUE(c.is_ok()) << text << ": " << c.status().to_string();
    EXPECT_EQ(c->can.base_id, want) << text;
  }
  for (const char* bad : {"0x", "-0x10", "0x+10", "0x1g", "0300", "+0x10"}) {
    const std::string e = error_of(std::string("can: {base_id: ") + bad + "}");
    EXPECT_EQ(
        e.rfind(std::string("test.yaml: can.base_id: expected an integer 0x0..0x7FC, got \"") +
                    bad + "\"",
                0),
        0u)
        << e;
  }
}

// The same rule for numbers: strtod read "0x10" as 16 and "010" as 10 where YAML 1.1 says 8.
TEST(DaemonConfig, NumbersAreDecimal) {
  for (const char* bad : {"0x10", "010", "010.5", "+2", "1e", ".", "-", "1.2.3", "infinity"}) {
    const std::string e = error_of(std::string("logging: {stats_period_s: ") + bad + "}");
    EXPECT_EQ(e.rfind(std::string("test.yaml: logging.stats_period_s: expected a number 0..86400, "
                                  "got \"") +
                          bad + "\"",
                      0),
              0u)
        << e;
  }
  for (const auto& [text, want] : {std::pair<const char*, double>{"0", 0},
                                   {"0.5", 0.5},
                                   {".5", 0.5},
                                   {"5.", 5},
                                   {"1e3", 1000},
                                   {"2.5E-1", 0.25},
                                   {"10", 10}}) {
    auto c = parse_daemon_config(std::string("logging: {stats_period_s: ") + text + "}", "t.yaml");
    ASSERT_TRUE(c.is_ok()) << text << ": " << c.status().to_string();
    EXPECT_DOUBLE_EQ(c->logging.stats_period_s, want) << text;
  }
  EXPECT_NE(error_of("sectors: {footprint: [[0x1, 0.2], [-0.3, 0.2], [-0.3, -0.2]]}")
                .find("sectors.footprint[0]: expected a number -10..10, got \"0x1\""),
            std::string::npos);
  EXPECT_NE(error_of("mount: {height_m: 1e400}").find("mount.height_m: expected a number"),
            std::string::npos);
}

TEST(DaemonConfig, UnknownKeysAtEveryLevel) {
  EXPECT_EQ(error_of("cmaera: {}"),
            "test.yaml: cmaera: unknown key (expected one of: camera, model, mount, sectors, "
            "can, health, logging, realtime, web)");
  EXPECT_NE(error_of("camera: {devcie: /dev/video1}").find("camera.devcie: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("realtime: {mlock: true}").find("realtime.mlock: unknown key"),
            std::string::npos);
}

TEST(DaemonConfig, RepeatedKey) {
  EXPECT_EQ(error_of("model:\n  threads: 2\n  threads: 3\n"),
            "test.yaml: model.threads: repeated key");
}

TEST(DaemonConfig, WrongShapes) {
  EXPECT_EQ(error_of("camera: /dev/video0"),
            "test.yaml: camera: expected a mapping of keys, got \"/dev/video0\"");
  EXPECT_EQ(error_of("camera: {width: {a: 1}}"),
            "test.yaml: camera.width: expected an integer 16..16384, got a mapping");
  EXPECT_EQ(error_of("model: {path: [a, b]}"),
            "test.yaml: model.path: expected a non-empty string, got a list");
  EXPECT_EQ(error_of("- just\n- a list\n"), "test.yaml: expected a mapping of keys, got a list");
}

TEST(DaemonConfig, BadNumbers) {
  EXPECT_EQ(error_of("mount: {height_m: 0}"),
            "test.yaml: mount.height_m: expected a number above 0..10, got \"0\"");
  EXPECT_EQ(error_of("mount: {pitch_deg: nan}"),
            "test.yaml: mount.pitch_deg: expected a number -90..90, got \"nan\"");
  EXPECT_EQ(error_of("sectors: {percentile: 5%}"),
            "test.yaml: sectors.percentile: expected a number 0..50, got \"5%\"");
  EXPECT_EQ(error_of("can: {status_hz: 0}"),
            "test.yaml: can.status_hz: expected a number above 0..1000, got \"0\"");
}

TEST(DaemonConfig, BooleansAreTrueOrFalseOnly) {
  EXPECT_EQ(error_of("can: {fd: yes}"), "test.yaml: can.fd: expected true or false, got \"yes\"");
  EXPECT_EQ(error_of("realtime: {mlockall: 1}"),
            "test.yaml: realtime.mlockall: expected true or false, got \"1\"");
}

TEST(DaemonConfig, ChoicesListTheAlternatives) {
  EXPECT_EQ(error_of("camera: {backend: usb}"),
            "test.yaml: camera.backend: expected one of v4l2, libcamera, replay, recording, got "
            "\"usb\"");
  EXPECT_EQ(error_of("camera: {format: bgr}"),
            "test.yaml: camera.format: expected one of rgb24, yuyv, nv12, mjpeg, got \"bgr\"");
  EXPECT_EQ(error_of("model: {precision: fp16}"),
            "test.yaml: model.precision: expected one of fp32, int8, got \"fp16\"");
  EXPECT_EQ(error_of("can: {backend: slcan}"),
            "test.yaml: can.backend: expected one of socketcan, log, got \"slcan\"");
}

TEST(DaemonConfig, Lists) {
  EXPECT_EQ(error_of("realtime: {cpu_affinity: 2}"),
            "test.yaml: realtime.cpu_affinity: expected a non-empty list of CPU numbers, got "
            "\"2\"");
  EXPECT_EQ(error_of("realtime: {cpu_affinity: [0, two]}"),
            "test.yaml: realtime.cpu_affinity[1]: expected a CPU number 0..1023, got \"two\"");
  EXPECT_EQ(error_of("sectors: {footprint: [[0.3, 0.2], [0, 1]]}"),
            "test.yaml: sectors.footprint: expected a list of 3..16 [x, y] points in metres, got "
            "a list");
  EXPECT_EQ(error_of("sectors: {footprint: [[0.3, 0.2], [0, 1], [1]]}"),
            "test.yaml: sectors.footprint[2]: expected [x, y], got a list");
  // Three points that do not surround the robot's centre: nav's own check, under the key.
  const std::string e = error_of("sectors: {footprint: [[1, 1], [2, 1], [2, 2]]}");
  EXPECT_EQ(e.rfind("test.yaml: sectors.footprint: ", 0), 0u) << e;
}

TEST(DaemonConfig, RulesAcrossKeys) {
  EXPECT_EQ(error_of("sectors: {robot_height_m: 0.04}"),
            "test.yaml: sectors.robot_height_m: must be greater than min_obstacle_height_m");
  EXPECT_EQ(error_of("sectors: {ceiling_label: 9}"),
            "test.yaml: sectors.ceiling_label: must differ from floor_label");
  EXPECT_EQ(error_of("can: {backend: log}"), "test.yaml: can.log_path: required with backend log");
  EXPECT_EQ(error_of("can: {interface: a_very_long_name0}"),
            "test.yaml: can.interface: longer than 15 characters");
}

TEST(DaemonConfig, SyntaxErrorsGiveLineAndColumn) {
  const std::string e = error_of("camera:\n  width: 640\n  height: [1, 2\n");
  EXPECT_EQ(e.rfind("test.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find(": not valid YAML: "), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml:4:"), std::string::npos) << e;  // where the list was left open
}

TEST(DaemonConfig, MissingFile) {
  auto r = read_daemon_config("/nonexistent/panonav.yaml");
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("/nonexistent/panonav.yaml"), std::string::npos);
}

}  // namespace
}  // namespace panonav::app
