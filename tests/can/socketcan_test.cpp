// SPDX-License-Identifier: Apache-2.0
// The SocketCAN backend against a real kernel vcan interface, with can-utils' candump reading
// back what panonav sent. Where vcan cannot be created (no vcan module, no CAP_NET_ADMIN) the
// real-socket tests skip and say so; the argument checks run everywhere.
#include <gtest/gtest.h>
#include <net/if.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "can/can_log_bus.hpp"
#include "can/socketcan_bus.hpp"
#include "panonav/can_scan_sender.hpp"

extern "C" {
#include "scan_assembler.h"
}

namespace {

using namespace std::chrono_literals;
using panonav::SocketCanBus;

constexpr const char* kIface = "vcan0";

panonav::SocketCanOptions options(const char* iface, bool fd = false,
                                  std::vector<panonav::CanFilter> filters = {}) {
  panonav::SocketCanOptions o;
  o.interface = iface;
  o.fd = fd;
  o.receive_filters = std::move(filters);
  return o;
}

int run(const std::string& cmd) {
  return std::system((cmd + " >/dev/null 2>&1").c_str());
}

// Runs `cmd` and returns its exit status, with what it printed in *output.
int run_capture(const std::string& cmd, std::string* output) {
  std::FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return -1;
  char buf[256];
  while (std::fgets(buf, sizeof(buf), p) != nullptr) *output += buf;
  const int rc = ::pclose(p);
  while (!output->empty() && output->back() == '\n') output->pop_back();
  return rc;
}

// Empty when vcan0 is up and CAN FD capable; otherwise why not.
std::string setup_vcan() {
  std::string said;
  if (if_nametoindex(kIface) == 0 &&
      run_capture(std::string("ip link add dev ") + kIface + " type vcan", &said) != 0) {
    return "'ip link add dev vcan0 type vcan' failed (" + said +
           "): this kernel has no vcan module or the test lacks CAP_NET_ADMIN";
  }
  if (run(std::string("ip link set ") + kIface + " mtu 72") != 0 ||
      run(std::string("ip link set ") + kIface + " up") != 0) {
    return "vcan0 exists but could not be set up (mtu 72, up)";
  }
  return {};
}

TEST(SocketCan, MissingInterfaceIsNamed) {
  auto r = SocketCanBus::open(options("pnnocan7"));
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), panonav::StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("'pnnocan7'"), std::string::npos) << r.status().message();
  auto bad = SocketCanBus::open(options("an-interface-name-too-long"));
  EXPECT_EQ(bad.status().code(), panonav::StatusCode::kInvalidArgument);
}

TEST(SocketCan, VcanEndToEndWithCandump) {
  const std::string why = setup_vcan();
  if (!why.empty()) {
    std::printf("[ SKIPPED  ] SocketCAN real-socket test did not run: %s\n", why.c_str());
    GTEST_SKIP() << "vcan unavailable, real-socket SocketCAN test skipped: " << why;
  }
  std::printf("[ RUNNING  ] SocketCAN real-socket test on %s\n", kIface);
  const bool have_candump = run("command -v candump") == 0;
  const auto log = std::filesystem::temp_directory_path() /
                   ("panonav_candump_" + std::to_string(::getpid()) + ".log");
  pid_t candump = -1;
  if (have_candump) {
    candump = ::fork();
    if (candump == 0) {
      std::FILE* out = std::freopen(log.c_str(), "w", stdout);
      if (out == nullptr) _exit(127);
      ::execlp("candump", "candump", "-L", kIface, static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(300ms);
  }

  const std::uint32_t base = PANONAV_CAN_DEFAULT_BASE_ID;
  auto rx_bus = SocketCanBus::open(options(kIface, true, {{base, 0x7FC}}));
  ASSERT_TRUE(rx_bus.is_ok()) << rx_bus.status().to_string();
  auto tx_bus = SocketCanBus::open(options(kIface, true));
  ASSERT_TRUE(tx_bus.is_ok()) << tx_bus.status().to_string();

  // Noise outside our ID block must be filtered out by the kernel.
  panonav::CanFrame noise;
  noise.id = 0x123;
  noise.len = 2;
  ASSERT_TRUE((*tx_bus)->send(noise).is_ok());

  panonav::CanScanSender classic(**tx_bus, {base, false});
  panonav::CanScanSender fd(**tx_bus, {base, true});
  panonav::SectorScan s;
  s.count = 45;
  for (int i = 0; i < 45; ++i)
    s.sectors[static_cast<size_t>(i)] = {0.1f * i, panonav::SectorState::kObstacle};
  s.sequence = 1;
  s.timestamp_ns = 1'000'000;
  ASSERT_TRUE(classic.send(s).is_ok());
  s.sequence = 2;
  s.timestamp_ns = 2'000'000;
  ASSERT_TRUE(fd.send(s).is_ok());
  ASSERT_EQ((*tx_bus)->queued(), 0u);

  panonav_can_rx rx;
  panonav_can_rx_init(&rx, base, 1000);
  std::vector<panonav::CanFrame> received;
  int scans = 0;
  while (true) {
    auto f = (*rx_bus)->receive(500ms);
    if (!f.is_ok()) break;
    EXPECT_NE(f->id, 0x123u) << "kernel filter let noise through";
    received.push_back(*f);
    const auto c = panonav::from_can_frame(*f);
    scans += panonav_can_rx_feed(&rx, &c, 0, nullptr) == PANONAV_CAN_RX_SCAN;
  }
  EXPECT_EQ(scans, 2);
  EXPECT_EQ(received.size(), 1 + 23 + 1 + 2u);

  if (have_candump) {
    std::this_thread::sleep_for(200ms);
    ::kill(candump, SIGTERM);
    ::waitpid(candump, nullptr, 0);
    std::ifstream in(log);
    std::vector<std::string> dumped;
    std::string line;
    while (std::getline(in, line)) {
      const auto p = line.find(") ");
      if (p == std::string::npos) continue;
      // Kernels since 6.0 mark received CAN FD frames with CANFD_FDF (0x4) in their flags, which
      // candump prints in the nibble after "##"; our own lines write 0 there.
      const auto flags = line.find("##");
      if (flags != std::string::npos && flags + 2 < line.size() && line[flags + 2] >= '4' &&
          line[flags + 2] <= '7') {
        line[flags + 2] = static_cast<char>(line[flags + 2] - 4);
      }
      dumped.push_back(line.substr(p + 2));
    }
    std::vector<std::string> ours;
    for (const auto& f : received) {
      char buf[200];
      panonav::format_candump_line(f, 0, kIface, buf, sizeof(buf));
      std::string l(buf);
      ours.push_back(l.substr(l.find(") ") + 2, l.size() - l.find(") ") - 3));
    }
    ASSERT_GE(dumped.size(), ours.size() + 1);
    EXPECT_EQ(dumped[0], std::string(kIface) + " 123#0000");
    EXPECT_EQ(std::vector<std::string>(dumped.begin() + 1, dumped.end()), ours);
    std::filesystem::remove(log);
  } else {
    std::printf("candump (can-utils) not installed: the candump read-back part did not run\n");
  }

  // Interface down and up again: the sender reopens and carries on.
  ASSERT_EQ(run(std::string("ip link set ") + kIface + " down"), 0);
  EXPECT_FALSE(classic.send(s).is_ok());
  ASSERT_EQ(run(std::string("ip link set ") + kIface + " up"), 0);
  std::this_thread::sleep_for(250ms);
  s.sequence = 3;
  s.timestamp_ns = 3'000'000;
  EXPECT_TRUE(classic.send(s).is_ok());
  EXPECT_GE((*tx_bus)->counters().reopened, 1u);
}

}  // namespace
