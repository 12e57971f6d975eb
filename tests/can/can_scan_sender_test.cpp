// SPDX-License-Identifier: Apache-2.0
// SectorScan -> CAN frames through a mock bus, read back by the firmware's own assembler and
// motor guard: the daemon and the firmware agree end to end.
#include <gtest/gtest.h>

#include <cmath>

#include "can/mock_can_bus.hpp"
#include "panonav/can_scan_sender.hpp"

extern "C" {
#include "motor_guard.h"
#include "scan_assembler.h"
}

namespace {

using panonav::CanScanSender;
using panonav::SectorScan;
using panonav::SectorState;

SectorScan scan_of(int n, std::uint32_t seq, std::uint64_t ts_ns) {
  SectorScan s;
  s.count = n;
  s.angle_increment_rad = 2.0f * 3.14159265f / static_cast<float>(n);
  s.sequence = seq;
  s.timestamp_ns = ts_ns;
  for (int i = 0; i < n; ++i) {
    s.sectors[static_cast<size_t>(i)].range_m = 0.01f * static_cast<float>((i * 37) % 1000);
    s.sectors[static_cast<size_t>(i)].state = static_cast<SectorState>(i % 3);
  }
  return s;
}

int feed(panonav_can_rx& rx, const std::vector<panonav::CanFrame>& frames, size_t from = 0) {
  int rc = -100;
  for (size_t i = from; i < frames.size(); ++i) {
    const auto f = panonav::from_can_frame(frames[i]);
    rc = panonav_can_rx_feed(&rx, &f, 0, nullptr);
  }
  return rc;
}

TEST(CanScanSender, EveryCountBothSizesReachTheAssembler) {
  for (bool fd : {false, true}) {
    panonav_test::MockCanBus bus;
    CanScanSender sender(bus, {PANONAV_CAN_DEFAULT_BASE_ID, fd});
    panonav_can_rx rx;
    panonav_can_rx_init(&rx, PANONAV_CAN_DEFAULT_BASE_ID, 100);
    for (int n = 1; n <= panonav::kMaxSectors; ++n) {
      const size_t before = bus.sent.size();
      const auto s = scan_of(n, static_cast<std::uint32_t>(n), 1'000'000'000ull * n);
      ASSERT_TRUE(sender.send(s).is_ok());
      ASSERT_EQ(feed(rx, bus.sent, before), PANONAV_CAN_RX_SCAN) << n << (fd ? " fd" : "");
      SectorScan back;
      panonav::from_can_scan(rx.scan, back);
      ASSERT_EQ(back.count, n);
      EXPECT_EQ(back.timestamp_ns, s.timestamp_ns);
      for (int i = 0; i < n; ++i) {
        const auto& a = s.sectors[static_cast<size_t>(i)];
        const auto& b = back.sectors[static_cast<size_t>(i)];
        ASSERT_NEAR(b.range_m, a.range_m, 0.005f) << n << "/" << i;
        ASSERT_EQ(b.state, a.state);
      }
    }
    EXPECT_EQ(bus.scans_ended, panonav::kMaxSectors);
    for (const auto& f : bus.sent) EXPECT_EQ(f.fd, fd && f.len == 64);
  }
}

TEST(CanScanSender, ConversionSaturatesAndNeverInventsFreeSpace) {
  SectorScan s = scan_of(3, 1, 0);
  s.sectors[0] = {-2.0f, SectorState::kFree};
  s.sectors[1] = {1e6f, SectorState::kObstacle};
  s.sectors[2] = {std::nanf(""), static_cast<SectorState>(7)};
  panonav_can_scan out{};
  ASSERT_TRUE(panonav::to_can_scan(s, false, out).is_ok());
  EXPECT_EQ(out.sectors[0].range_cm, 0);
  EXPECT_EQ(out.sectors[1].range_cm, PANONAV_CAN_RANGE_MAX_CM);
  EXPECT_EQ(out.sectors[2].range_cm, 0);
  EXPECT_EQ(out.sectors[2].state, PANONAV_CAN_STATE_UNKNOWN);
  s.count = 0;
  const auto st = panonav::to_can_scan(s, false, out);
  EXPECT_EQ(st.code(), panonav::StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("sector count 0"), std::string::npos) << st.message();
}

TEST(CanScanSender, HeartbeatAndStopScanDriveTheMotorGuard) {
  panonav_test::MockCanBus bus;
  CanScanSender sender(bus, {});
  panonav_guard_config cfg;
  panonav_guard_default_config(&cfg);
  panonav_guard g;
  ASSERT_EQ(panonav_guard_init(&g, &cfg), 0);
  auto deliver = [&](std::uint32_t now) {
    for (const auto& f : bus.sent) {
      const auto c = panonav::from_can_frame(f);
      panonav_guard_on_frame(&g, &c, now);
    }
    bus.sent.clear();
  };
  SectorScan s = scan_of(36, 5, 5'000'000);
  for (auto& sec : s.sectors) sec = {4.0f, SectorState::kFree};
  ASSERT_TRUE(sender.send_status(0, 12).is_ok());
  ASSERT_TRUE(sender.send(s).is_ok());
  deliver(0);
  float v = 0, w = 0;
  panonav_guard_limit(&g, 1.0f, 0.0f, 0, &v, &w);
  EXPECT_GT(v, 0.0f);
  ASSERT_TRUE(sender.send_stop().is_ok());
  deliver(10);
  panonav_guard_limit(&g, 1.0f, 0.0f, 10, &v, &w);
  EXPECT_EQ(v, 0.0f) << "the final stop scan is accepted as newer and means no free space";
}

TEST(CanScanSender, BusErrorsAreReported) {
  panonav_test::MockCanBus bus;
  bus.fail_sends = true;
  CanScanSender sender(bus, {});
  const auto st = sender.send(scan_of(4, 1, 0));
  EXPECT_EQ(st.code(), panonav::StatusCode::kIoError);
  EXPECT_EQ(bus.scans_ended, 1);
}

}  // namespace
