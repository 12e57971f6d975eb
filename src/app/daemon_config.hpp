// SPDX-License-Identifier: Apache-2.0
// The daemon's one configuration file (YAML, docs/CONFIG.md lists every key): camera, model,
// mount and sectors (nav::FreeSpaceOptions), CAN, health limits, logging and real-time
// settings. Every key is optional (the default stands); an unknown key, a repeated key or a
// value of the wrong type or range is an error naming the key's path, e.g.
//   panonav.yaml: can.base_id: expected an integer 0x0..0x7FC, got "x"
// Integers are decimal without a leading zero (hex only for can.base_id), numbers decimal:
// daemon_config_numbers.hpp says why.
// Load-time only: parsing allocates.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nav/free_space_options.hpp"
#include "panonav/cameras.hpp"
#include "panonav/can_buses.hpp"
#include "panonav/isa.hpp"
#include "panonav/model.hpp"
#include "panonav/pixel_format.hpp"
#include "panonav/status.hpp"
#include "vision/preprocessor.hpp"

namespace panonav::app {

// The camera section: what open_camera() takes (panonav/cameras.hpp), and what the daemon does
// with the frames.
struct CameraConfig : CameraOptions {
  int timeout_ms = 500;  // no frame for this long is a camera fault
  vision::PreprocessFilter filter = vision::PreprocessFilter::kAuto;
};

struct ModelConfig {
  std::string path = "models/room-lite.safetensors";
  int threads = 2;                         // engine threads, including the inference thread itself
  Precision precision = Precision::kFp32;  // must be what the weight file holds
  std::optional<Isa> isa;                  // unset: PANONAV_ISA, else the best this CPU runs
};

using CanBackend = CanBusBackend;  // panonav/can_buses.hpp

struct CanConfig {
  CanBackend backend = CanBackend::kSocketCan;
  std::string interface = "can0";  // SocketCAN interface; the interface name in a log
  std::string log_path;            // backend log: candump -L file the frames are appended to
  std::uint32_t base_id = 0x300;
  bool fd = false;
  int queue_frames = 1024;  // SocketCAN transmit queue
  // Sends that keep failing for longer than this raise the bus fault (0: the first failure).
  int tx_timeout_ms = 50;
  double status_hz = 10.0;  // heartbeat rate
};

struct HealthConfig {
  int latency_budget_ms = 0;  // camera-to-CAN latency above this sets the latency bit; 0: off
  int stall_ms = 2000;        // no scan sent for this long: latency bit, systemd watchdog starves
};

struct LoggingConfig {
  double stats_period_s = 10.0;  // 0: no statistics lines
};

struct RealtimeConfig {
  bool mlockall = false;
  int sched_fifo_priority = 0;    // 0: normal scheduling; 1..99: SCHED_FIFO at this priority
  std::vector<int> cpu_affinity;  // empty: any CPU
};

// The live view (docs/CONFIG.md, "web"): off unless enabled. Listening beyond loopback needs a
// token, which every request must then carry (Authorization: Bearer, or ?token=).
struct WebConfig {
  bool enabled = false;
  std::string host = "127.0.0.1";  // listen: HOST:PORT
  int port = 8080;
  std::string token;   // "" allowed only on a loopback address
  double max_fps = 2;  // overlays rendered and encoded per second at most, with clients only
  int jpeg_quality = 80;
};

// True for 127.0.0.0/8, ::1 and "localhost".
inline bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

struct DaemonConfig {
  CameraConfig camera;
  ModelConfig model;
  nav::FreeSpaceOptions free_space;  // from the mount and sectors sections
  CanConfig can;
  HealthConfig health;
  LoggingConfig logging;
  RealtimeConfig realtime;
  WebConfig web;
};

// Parses YAML `text`; `name` (usually the path) prefixes every error.
Result<DaemonConfig> parse_daemon_config(std::string_view text, const std::string& name);

// The largest configuration file read: 25 times the complete example (config/panonav.yaml,
// every key with its comment, 2.5 KB), so no real configuration comes near it, while a wrong
// path (a log, an image, a device) is refused before it is read and yaml-cpp's tree stays small.
inline constexpr std::uint64_t kMaxDaemonConfigBytes = 64 * 1024;

// Reads and parses the file at `path`: a regular file of at most kMaxDaemonConfigBytes, opened
// without blocking (a FIFO or device is refused at once, naming the path and what it is).
Result<DaemonConfig> read_daemon_config(const std::string& path);

// False when the build has no yaml-cpp (the parsers then answer Unsupported).
bool daemon_config_available();

}  // namespace panonav::app
