// SPDX-License-Identifier: Apache-2.0
// panonav's SocketCAN backend and scan sender against the kernel's vcan driver, inside the VM of
// tests/vm/run-vm-tests.sh (the guest's /init creates vcan0). can-utils' candump records what
// reached the interface; the firmware_if decoder and the reference motor guard read that record
// back, as the motor controller would.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <regex>
#include <thread>

#include "can/socketcan_bus.hpp"
#include "panonav/can_scan_sender.hpp"
#include "vm/vm_support.hpp"

extern "C" {
#include "motor_guard.h"
#include "scan_assembler.h"
}

namespace {

using namespace std::chrono_literals;
using panonav::SectorScan;
using panonav::SectorState;
using panonav::SocketCanBus;
using panonav::vm::Candump;
using panonav::vm::LoggedFrame;
using panonav::vm::sh;

constexpr const char* kIface = "vcan0";

// iproute2's ip and tc by full path: the guest's busybox shell runs its own applets of those
// names first, and busybox tc has no tbf.
std::string ip() {
  const char* p = std::getenv("PANONAV_VM_IP");
  return p != nullptr ? p : "ip";
}
std::string tc() {
  const char* p = std::getenv("PANONAV_VM_TC");
  return p != nullptr ? p : "tc";
}
constexpr std::uint32_t kBase = PANONAV_CAN_DEFAULT_BASE_ID;

panonav::SocketCanOptions tx_options(bool fd, size_t queue = 1024) {
  panonav::SocketCanOptions o;
  o.interface = kIface;
  o.fd = fd;
  o.queue_frames = queue;
  return o;
}

class VcanSocketCan : public ::testing::Test {
 protected:
  void SetUp() override {
    // A test that failed half-way may have left the interface down or shaped.
    (void)sh(tc() + std::string(" qdisc del dev ") + kIface + " root");
    const auto up = sh(ip() + std::string(" link set ") + kIface + " up");
    ASSERT_EQ(up.code, 0) << up.out;
    const auto show = sh(ip() + std::string(" -d link show ") + kIface);
    ASSERT_NE(show.out.find("vcan"), std::string::npos) << show.out;
    ASSERT_NE(show.out.find("mtu 72"), std::string::npos) << "vcan0 is not CAN FD: " << show.out;
  }
};

// What the receiver must decode for `s`, worked out here rather than by the sender's code:
// centimetres rounded (in float arithmetic) and saturated at 14 bits, negative as 0.
std::uint16_t expected_cm(float m) {
  if (!(m > 0.0f)) return 0;
  // In float, as the firmware does: 6.165f * 100 is 616.5f, which rounds to 617.
  return static_cast<std::uint16_t>(
      std::min<long>(std::lround(m * 100.0f), PANONAV_CAN_RANGE_MAX_CM));
}

void expect_scan_equal(const SectorScan& sent, bool fd, const panonav_can_scan& got) {
  SCOPED_TRACE("scan " + std::to_string(sent.sequence));
  EXPECT_EQ(got.header.sequence, sent.sequence & 0xFFu);
  EXPECT_EQ(got.header.flags, fd ? PANONAV_CAN_SCAN_FLAG_FD : 0u);
  EXPECT_EQ(got.header.count, sent.count);
  EXPECT_EQ(got.header.timestamp_ms, (sent.timestamp_ns / 1000000u) & PANONAV_CAN_TIMESTAMP_MASK);
  int wrong = 0;
  for (int i = 0; i < sent.count; ++i) {
    const auto& s = sent.sectors[static_cast<size_t>(i)];
    const auto& g = got.sectors[i];
    if (g.range_cm != expected_cm(s.range_m) || g.state != static_cast<std::uint8_t>(s.state)) {
      if (++wrong <= 5) {
        ADD_FAILURE() << "sector " << i << ": sent " << s.range_m << " m state "
                      << static_cast<int>(s.state) << ", decoded " << g.range_cm << " cm state "
                      << static_cast<int>(g.state);
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}

SectorScan make_scan(int count, std::uint32_t sequence, std::uint64_t timestamp_ns, float scale) {
  SectorScan s;
  s.count = count;
  s.angle_increment_rad = 6.2831853f / static_cast<float>(count);
  s.sequence = sequence;
  s.timestamp_ns = timestamp_ns;
  for (int i = 0; i < count; ++i) {
    auto& sec = s.sectors[static_cast<size_t>(i)];
    sec.state = static_cast<SectorState>(i % 3);
    sec.range_m = sec.state == SectorState::kUnknown ? 0.0f : scale * static_cast<float>(i + 1);
  }
  return s;
}

size_t frames_of(int count, bool fd) {
  return 1 + panonav_can_data_frames(static_cast<std::uint16_t>(count), fd);
}

// Scans of every shape (classic and CAN FD, 1 to 360 sectors, saturated and zero ranges) and
// heartbeats go out through SocketCAN; candump's record of vcan0, decoded by firmware_if, gives
// back every field; the motor guard limits speed by the obstacle ahead and stops on the stop scan.
TEST_F(VcanSocketCan, ScansReadBackByCandumpDecodeFieldForField) {
  Candump dump(kIface);
  const std::string started = dump.start();
  ASSERT_TRUE(started.empty()) << started;

  auto bus = SocketCanBus::open(tx_options(true));
  ASSERT_TRUE(bus.is_ok()) << bus.status().to_string();
  panonav::CanScanSender classic(**bus, {kBase, false});
  panonav::CanScanSender fd(**bus, {kBase, true});

  struct Sent {
    SectorScan scan;
    bool fd;
  };
  std::vector<Sent> sent;
  sent.push_back({make_scan(72, 10, 1'000'000'000, 0.137f), false});
  sent.push_back({make_scan(360, 11, 1'100'000'000, 0.0451f), true});
  sent.push_back({make_scan(1, 12, 1'200'000'000, 3.0f), false});
  SectorScan big = make_scan(45, 13, 1'300'000'000, 1.0f);
  big.sectors[1] = {200.0f, SectorState::kObstacle};  // beyond 163.83 m: saturates
  big.sectors[2] = {-1.0f, SectorState::kFree};       // negative: 0
  sent.push_back({big, true});
  // The guard's scan: free to 5 m all round but an obstacle 1.2 m away 10 degrees left.
  SectorScan guard_scan = make_scan(72, 14, 1'400'000'000, 1.0f);
  for (int i = 0; i < 72; ++i)
    guard_scan.sectors[static_cast<size_t>(i)] = {5.0f, SectorState::kFree};
  guard_scan.sectors[2] = {1.2f, SectorState::kObstacle};
  sent.push_back({guard_scan, false});

  size_t expected_frames = 0;
  for (const Sent& s : sent) {
    auto& sender = s.fd ? fd : classic;
    ASSERT_TRUE(sender.send(s.scan).is_ok());
    expected_frames += frames_of(s.scan.count, s.fd);
    ASSERT_TRUE(sender.send_status(PANONAV_CAN_HEALTH_DEGRADED_MODEL, 37).is_ok());
    ++expected_frames;
  }
  ASSERT_EQ((*bus)->queued(), 0u);
  EXPECT_EQ((*bus)->counters().frames_sent, expected_frames);

  std::vector<std::string> bad;
  const std::vector<LoggedFrame> log = dump.stop(&bad);
  EXPECT_TRUE(bad.empty()) << bad.front();
  ASSERT_EQ(log.size(), expected_frames) << "candump recorded another number of frames";

  panonav_guard guard;
  panonav_guard_config cfg;
  panonav_guard_default_config(&cfg);
  cfg.fault_mask = PANONAV_CAN_HEALTH_CAMERA | PANONAV_CAN_HEALTH_INFERENCE;
  ASSERT_EQ(panonav_guard_init(&guard, &cfg), PANONAV_CAN_OK);
  panonav_can_rx rx;
  panonav_can_rx_init(&rx, kBase, 1000);
  const double t0 = log.front().time_s;
  size_t next_scan = 0;
  int statuses = 0;
  std::uint32_t now_ms = 0;
  for (const LoggedFrame& l : log) {
    const panonav_can_frame f = panonav::from_can_frame(l.frame);
    now_ms = static_cast<std::uint32_t>((l.time_s - t0) * 1000.0);
    panonav_can_status st{};
    const int rc = panonav_can_rx_feed(&rx, &f, now_ms, &st);
    ASSERT_GE(rc, 0) << "decoder rejected frame " << std::hex << f.id << ": code " << std::dec
                     << rc;
    ASSERT_EQ(panonav_guard_on_frame(&guard, &f, now_ms), rc);
    if (rc == PANONAV_CAN_RX_SCAN) {
      ASSERT_LT(next_scan, sent.size());
      expect_scan_equal(sent[next_scan].scan, sent[next_scan].fd, rx.scan);
      ++next_scan;
    } else if (rc == PANONAV_CAN_RX_STATUS) {
      ++statuses;
      EXPECT_EQ(st.version, PANONAV_CAN_PROTOCOL_VERSION);
      EXPECT_EQ(st.health, PANONAV_CAN_HEALTH_DEGRADED_MODEL);
      EXPECT_EQ(st.latency_ms, 37u);
      EXPECT_EQ(st.last_sequence, sent[next_scan - 1].scan.sequence & 0xFFu);
    }
  }
  EXPECT_EQ(next_scan, sent.size());
  EXPECT_EQ(statuses, static_cast<int>(sent.size()));
  EXPECT_EQ(rx.counters.accepted, sent.size());
  EXPECT_EQ(rx.counters.crc + rx.counters.malformed + rx.counters.mixed + rx.counters.sequence, 0u);

  // The guard took the last scan: 1.2 m ahead, 5 m behind.
  EXPECT_NEAR(panonav_guard_free_m(&guard, 1.0f, now_ms), 1.2f, 1e-4f);
  EXPECT_NEAR(panonav_guard_free_m(&guard, -1.0f, now_ms), 5.0f, 1e-4f);
  float v = 0, w = 0;
  panonav_guard_limit(&guard, 1.0f, 0.3f, now_ms, &v, &w);
  EXPECT_NEAR(v, panonav_guard_stopping_speed(&cfg, 1.2f), 1e-4f);
  EXPECT_LT(v, 1.0f);
  EXPECT_FLOAT_EQ(w, 0.3f);
  std::printf(
      "%zu frames recorded by candump, %zu scans and %d heartbeats decoded; guard: "
      "forward 1.0 m/s limited to %.3f m/s\n",
      log.size(), next_scan, statuses, static_cast<double>(v));

  // The stop scan through the same path: the guard stops.
  Candump dump2(kIface);
  ASSERT_TRUE(dump2.start().empty());
  ASSERT_TRUE(classic.send_stop().is_ok());
  const auto stop_log = dump2.stop();
  ASSERT_EQ(stop_log.size(), 1 + panonav_can_data_frames(72, false));
  int rc = 0;
  for (const LoggedFrame& l : stop_log) {
    const panonav_can_frame f = panonav::from_can_frame(l.frame);
    rc = panonav_guard_on_frame(&guard, &f, now_ms + 1);
  }
  ASSERT_EQ(rc, PANONAV_CAN_RX_SCAN);
  EXPECT_NE(guard.rx.scan.header.flags & PANONAV_CAN_SCAN_FLAG_STOP, 0u);
  panonav_guard_limit(&guard, 1.0f, 0.3f, now_ms + 1, &v, &w);
  EXPECT_EQ(v, 0.0f);
  EXPECT_EQ(w, 0.0f);
}

// `ip link set vcan0 down`: sends fail at once with a message (never block), the backend closes
// its socket; after `up` it reopens on a later send and the scans reach the bus again.
TEST_F(VcanSocketCan, SurvivesInterfaceDownAndUp) {
  panonav::SocketCanOptions o = tx_options(false);
  o.reopen_interval = 200ms;
  auto bus = SocketCanBus::open(o);
  ASSERT_TRUE(bus.is_ok()) << bus.status().to_string();
  panonav::CanScanSender sender(**bus, {kBase, false});
  SectorScan s = make_scan(72, 1, 10'000'000, 0.1f);
  ASSERT_TRUE(sender.send(s).is_ok());

  ASSERT_EQ(sh(ip() + std::string(" link set ") + kIface + " down").code, 0);
  s.sequence = 2;
  s.timestamp_ns = 20'000'000;
  const auto t0 = std::chrono::steady_clock::now();
  const panonav::Status down = sender.send(s);
  std::printf("send while down: %s\n", down.to_string().c_str());
  EXPECT_FALSE(down.is_ok());
  EXPECT_NE(down.message().find(kIface), std::string::npos) << down.message();
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(sender.send(s).is_ok());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s) << "sends while down took too long";
  EXPECT_EQ((*bus)->queued(), 0u) << "frames queued for a down interface would be stale";

  ASSERT_EQ(sh(ip() + std::string(" link set ") + kIface + " up").code, 0);
  Candump dump(kIface);
  ASSERT_TRUE(dump.start().empty());
  std::this_thread::sleep_for(250ms);  // past the reopen interval
  s.sequence = 3;
  s.timestamp_ns = 30'000'000;
  const panonav::Status again = sender.send(s);
  EXPECT_TRUE(again.is_ok()) << again.to_string();
  EXPECT_TRUE((*bus)->is_open());
  // At least once: binding to a down interface succeeds, so the backend may also have reopened
  // (and closed again) while the interface was still down.
  EXPECT_GE((*bus)->counters().reopened, 1u);
  const auto log = dump.stop();
  panonav_can_rx rx;
  panonav_can_rx_init(&rx, kBase, 1000);
  int scans = 0;
  for (const LoggedFrame& l : log) {
    const panonav_can_frame f = panonav::from_can_frame(l.frame);
    if (panonav_can_rx_feed(&rx, &f, 0, nullptr) == PANONAV_CAN_RX_SCAN) {
      ++scans;
      expect_scan_equal(s, false, rx.scan);
    }
  }
  EXPECT_EQ(scans, 1) << log.size() << " frames after up";
}

// A flood onto a bus slower than the sender. vcan itself never pushes back (it loops frames
// back at once), so the interface is given a token-bucket qdisc as slow as a real bus, whose
// queue overflows: the kernel answers ENOBUFS. The backend must never block, must drop the
// oldest queued scan and count it, and the receiver must only ever see whole, newer scans.
TEST_F(VcanSocketCan, FloodOnSlowInterfaceEnobufsDropsOldestNeverBlocks) {
  // About 1600 classic frames/s (a 250 kbit/s bus carries ~2000), a queue of 64 frames.
  const auto shaped =
      sh(tc() + " qdisc add dev " + kIface + " root tbf rate 200kbit burst 1600 limit 1024");
  ASSERT_EQ(shaped.code, 0) << "tc qdisc add ... tbf: " << shaped.out;

  Candump dump(kIface);
  ASSERT_TRUE(dump.start().empty());
  constexpr size_t kQueue = 128;
  auto bus = SocketCanBus::open(tx_options(false, kQueue));
  ASSERT_TRUE(bus.is_ok()) << bus.status().to_string();
  panonav::CanScanSender sender(**bus, {kBase, false});

  constexpr int kScans = 300;
  // Made before the flood, so that nothing in the loop but the sends touches the kernel.
  std::map<std::uint32_t, SectorScan> by_time_ms;  // sequences wrap at 256, time stamps not
  for (int k = 0; k < kScans; ++k) {
    by_time_ms[static_cast<std::uint32_t>(k + 1)] =
        make_scan(72, static_cast<std::uint32_t>(k), 1'000'000ull * (k + 1),
                  0.01f * static_cast<float>(k % 50 + 1));
  }
  std::chrono::nanoseconds worst{0};
  size_t pushed = 0;
  // A thread that blocks in the kernel is switched out voluntarily; one that only runs long
  // (the emulator's host thread preempted) is not. So "never blocks" is measured as no
  // voluntary context switch during the flood, not as a time bound.
  rusage before{};
  ASSERT_EQ(::getrusage(RUSAGE_THREAD, &before), 0);
  const auto flood_start = std::chrono::steady_clock::now();
  for (const auto& [ms, s] : by_time_ms) {
    const auto t0 = std::chrono::steady_clock::now();
    const panonav::Status st = sender.send(s);
    worst = std::max(worst, std::chrono::steady_clock::now() - t0);
    EXPECT_TRUE(st.is_ok()) << st.to_string();
    pushed += frames_of(72, false);
    ASSERT_LE((*bus)->queued(), kQueue);
  }
  const double flood_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - flood_start).count();
  rusage after{};
  ASSERT_EQ(::getrusage(RUSAGE_THREAD, &after), 0);
  const long slept = after.ru_nvcsw - before.ru_nvcsw;
  const panonav::CanBusCounters c = (*bus)->counters();
  const auto qdisc = sh(tc() + std::string(" -s qdisc show dev ") + kIface);
  std::printf(
      "flood: %d scans (%zu frames) in %.3f s, slowest send %.3f ms, %ld voluntary context "
      "switches; sent %llu, dropped %llu frames in %llu scans, %zu still queued\n%s",
      kScans, pushed, flood_s, std::chrono::duration<double, std::milli>(worst).count(), slept,
      static_cast<unsigned long long>(c.frames_sent),
      static_cast<unsigned long long>(c.frames_dropped),
      static_cast<unsigned long long>(c.scans_dropped), (*bus)->queued(), qdisc.out.c_str());
  EXPECT_EQ(slept, 0) << "the sending thread blocked " << slept << " time(s)";
  EXPECT_LT(worst, 1s) << "a send took longer than the emulator's hiccups explain";
  EXPECT_GT(c.scans_dropped, 0u);
  // Whole scans, each counted once: never more than were sent.
  EXPECT_LE(c.scans_dropped, static_cast<std::uint64_t>(kScans));
  EXPECT_EQ(c.frames_sent + c.frames_dropped + (*bus)->queued(), pushed);
  // The kernel's own count of what its full queue refused: the ENOBUFS path was taken.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(qdisc.out, m, std::regex("dropped ([0-9]+)"))) << qdisc.out;
  EXPECT_GT(std::stoull(m[1].str()), 0u) << "the qdisc never overflowed: no ENOBUFS";

  // Once the bus has room again, a new scan goes out whole.
  std::this_thread::sleep_for(500ms);
  (void)sh(tc() + std::string(" qdisc del dev ") + kIface + " root");
  std::this_thread::sleep_for(100ms);
  (void)(*bus)->flush();
  SectorScan last = make_scan(72, kScans, 1'000'000ull * (kScans + 100), 0.05f);
  ASSERT_TRUE(sender.send(last).is_ok());
  EXPECT_EQ((*bus)->queued(), 0u);
  std::this_thread::sleep_for(100ms);

  const auto log = dump.stop();
  panonav_can_rx rx;
  panonav_can_rx_init(&rx, kBase, 60000);
  int accepted = 0;
  bool got_last = false;
  std::uint32_t previous_ms = 0;
  for (const LoggedFrame& l : log) {
    const panonav_can_frame f = panonav::from_can_frame(l.frame);
    if (panonav_can_rx_feed(&rx, &f, 0, nullptr) != PANONAV_CAN_RX_SCAN) continue;
    ++accepted;
    const std::uint32_t ms = rx.scan.header.timestamp_ms;
    EXPECT_GT(ms, previous_ms) << "an older scan arrived after a newer one";
    previous_ms = ms;
    if (ms == last.timestamp_ns / 1000000u) {
      got_last = true;
      expect_scan_equal(last, false, rx.scan);
      continue;
    }
    const auto it = by_time_ms.find(ms);
    ASSERT_NE(it, by_time_ms.end()) << "a scan that was never sent: time " << ms << " ms";
    expect_scan_equal(it->second, false, rx.scan);
  }
  std::printf(
      "receiver: %zu frames, %d whole scans accepted, %u partial, %u mixed; the scan "
      "after the flood %s\n",
      log.size(), accepted, rx.counters.partial, rx.counters.mixed,
      got_last ? "arrived whole" : "is missing");
  EXPECT_TRUE(got_last);
  EXPECT_EQ(rx.counters.crc, 0u);
}

}  // namespace
