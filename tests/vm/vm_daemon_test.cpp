// SPDX-License-Identifier: Apache-2.0
// The daemon end to end on real drivers, inside the VM of tests/vm/run-vm-tests.sh: `panonav run`
// with vivid's /dev/video0 as the camera, the demo model, and vcan0 as the bus, for a few
// seconds, then SIGTERM. candump records the bus; firmware_if decodes the record.
//   PANONAV_VM_PANONAV   the panonav program (default /opt/panonav/bin/panonav)
//   PANONAV_VM_MODEL     the weight file (default /opt/panonav/models/demo-lite.safetensors)
//   PANONAV_VM_RUN_S     seconds to run before SIGTERM (default 5)
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "panonav/can_scan_sender.hpp"
#include "vm/vm_support.hpp"

extern "C" {
#include "motor_guard.h"
#include "scan_assembler.h"
}

namespace {

using namespace std::chrono_literals;
using panonav::vm::Candump;
using panonav::vm::LoggedFrame;

constexpr std::uint32_t kBase = PANONAV_CAN_DEFAULT_BASE_ID;
constexpr double kStatusHz = 10.0;
constexpr int kSectors = 72;

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : fallback;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DaemonInVm, RunsOnVividAndVcanThenStopsCleanlyOnSigterm) {
  const std::string panonav = env_or("PANONAV_VM_PANONAV", "/opt/panonav/bin/panonav");
  const std::string model = env_or("PANONAV_VM_MODEL", "/opt/panonav/models/demo-lite.safetensors");
  const int run_s = std::atoi(env_or("PANONAV_VM_RUN_S", "5").c_str());
  ASSERT_EQ(::access(panonav.c_str(), X_OK), 0) << panonav;
  ASSERT_EQ(::access(model.c_str(), R_OK), 0) << model;
  const std::string why = panonav::vm::set_frame_rate("/dev/video0", 30);
  ASSERT_TRUE(why.empty()) << why;

  const std::string config = "/tmp/vm_daemon.yaml";
  {
    std::ofstream c(config);
    c << "camera:\n  backend: v4l2\n  device: /dev/video0\n  format: yuyv\n"
         "  width: 640\n  height: 360\n  timeout_ms: 2000\n"
         "model:\n  path: "
      << model
      << "\n  threads: 2\n"
         "sectors:\n  count: "
      << kSectors
      << "\n"
         "can:\n  backend: socketcan\n  interface: vcan0\n  base_id: 0x300\n"
         "  status_hz: "
      << kStatusHz
      << "\n"
         "health:\n  stall_ms: 60000\n"
         "logging:\n  stats_period_s: 1\n";
  }
  const auto check = panonav::vm::sh(panonav + " run --config " + config + " --check");
  ASSERT_EQ(check.code, 0) << check.out;

  Candump dump("vcan0");
  ASSERT_TRUE(dump.start().empty());
  const std::string log_path = "/tmp/vm_daemon.log";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0 || ::dup2(fd, STDOUT_FILENO) < 0 || ::dup2(fd, STDERR_FILENO) < 0) _exit(126);
    ::execl(panonav.c_str(), panonav.c_str(), "run", "--config", config.c_str(),
            static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  bool exited = false;
  const bool running = panonav::vm::wait_until(
      [&] {
        if (::waitpid(pid, &status, WNOHANG) == pid) {
          exited = true;
          return true;
        }
        return read_file(log_path).find("panonav: running:") != std::string::npos;
      },
      120s);
  ASSERT_FALSE(exited) << "panonav run exited early:\n" << read_file(log_path);
  ASSERT_TRUE(running) << "panonav run not running after 120 s:\n" << read_file(log_path);
  const auto t_running = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(run_s));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const auto t_term = std::chrono::steady_clock::now();
  exited = panonav::vm::wait_until([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, 60s);
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_term).count();
  const double ran_s = std::chrono::duration<double>(t_term - t_running).count();
  std::this_thread::sleep_for(200ms);
  const std::vector<LoggedFrame> log = dump.stop();
  const std::string daemon_log = read_file(log_path);
  std::printf("--- panonav run (%.1f s, stopped %.2f s after SIGTERM) ---\n%s---\n", ran_s, stop_s,
              daemon_log.c_str());
  ASSERT_TRUE(exited) << "no exit within 60 s of SIGTERM";
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_NE(daemon_log.find("SIGTERM: stopping"), std::string::npos);
  ASSERT_FALSE(log.empty()) << "candump recorded nothing on vcan0";

  // Decode the whole record as the motor controller would.
  panonav_can_rx rx;
  panonav_can_rx_init(&rx, kBase, 1000);
  panonav_guard guard;
  panonav_guard_config cfg;
  panonav_guard_default_config(&cfg);
  ASSERT_EQ(panonav_guard_init(&guard, &cfg), PANONAV_CAN_OK);
  std::vector<double> status_times;
  std::vector<std::uint8_t> health;
  int scans = 0, stop_scans = 0;
  bool stop_was_last = false;
  size_t stop_index = 0;
  const double t0 = log.front().time_s;
  for (size_t i = 0; i < log.size(); ++i) {
    const panonav_can_frame f = panonav::from_can_frame(log[i].frame);
    const auto now_ms = static_cast<std::uint32_t>((log[i].time_s - t0) * 1000.0);
    panonav_can_status st{};
    const int rc = panonav_can_rx_feed(&rx, &f, now_ms, &st);
    (void)panonav_guard_on_frame(&guard, &f, now_ms);
    EXPECT_GE(rc, 0) << "frame " << i << " (id " << std::hex << f.id << std::dec
                     << ") rejected: code " << rc;
    if (rc == PANONAV_CAN_RX_STATUS) {
      status_times.push_back(log[i].time_s);
      health.push_back(st.health);
      stop_was_last = false;
    } else if (rc == PANONAV_CAN_RX_SCAN) {
      EXPECT_EQ(rx.scan.header.count, kSectors);
      if ((rx.scan.header.flags & PANONAV_CAN_SCAN_FLAG_STOP) != 0u) {
        ++stop_scans;
        stop_index = i;
        stop_was_last = true;
        for (int s = 0; s < kSectors; ++s) {
          EXPECT_EQ(rx.scan.sectors[s].state, PANONAV_CAN_STATE_UNKNOWN)
              << "stop scan sector " << s;
        }
      } else {
        ++scans;
        stop_was_last = false;
      }
    }
  }
  ASSERT_GE(status_times.size(), 2u);
  const double span = status_times.back() - status_times.front();
  const double hz = static_cast<double>(status_times.size() - 1) / span;
  int camera_ok = 0;
  for (std::uint8_t h : health) camera_ok += (h & PANONAV_CAN_HEALTH_CAMERA) == 0u;
  std::printf(
      "bus: %zu frames; %zu heartbeats over %.2f s = %.2f Hz (configured %.0f); %d of "
      "them without the camera fault bit; %d scans; %d stop scan(s), %s\n",
      log.size(), status_times.size(), span, hz, kStatusHz, camera_ok, scans, stop_scans,
      stop_was_last && stop_index + 1 == log.size() ? "the stop scan last"
                                                    : "the stop scan NOT last");
  EXPECT_NEAR(hz, kStatusHz, 0.2 * kStatusHz) << "heartbeat rate off by more than 20 %";
  // Heartbeats cover the run: about status_hz for every second between start and SIGTERM.
  EXPECT_GE(static_cast<double>(status_times.size()), 0.8 * kStatusHz * ran_s);
  EXPECT_GE(scans, 1) << "no perception scan reached the bus";
  EXPECT_GE(camera_ok, 1) << "the camera fault bit was set in every heartbeat";
  EXPECT_EQ(stop_scans, 1);
  EXPECT_TRUE(stop_was_last && stop_index + 1 == log.size())
      << "frames followed the stop scan on the bus";
  EXPECT_EQ(rx.counters.crc + rx.counters.malformed, 0u);
  // The guard holds still after the stop scan.
  float v = 1, w = 1;
  panonav_guard_limit(&guard, 1.0f, 0.5f,
                      static_cast<std::uint32_t>((log.back().time_s - t0) * 1000.0), &v, &w);
  EXPECT_EQ(v, 0.0f);
  EXPECT_EQ(w, 0.0f);
}

}  // namespace
