// SPDX-License-Identifier: Apache-2.0
// Every sector count and both frame sizes survive encode -> assemble unchanged.
#include <gtest/gtest.h>

#include "scan_fixture.hpp"

extern "C" {
#include "scan_assembler.h"
}

namespace {

using panonav_test::encode;
using panonav_test::make_scan;

class RoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(RoundTrip, EveryCountOneToMax) {
  const bool fd = GetParam();
  panonav_can_tx tx;
  panonav_can_tx_init(&tx, PANONAV_CAN_DEFAULT_BASE_ID);
  panonav_can_rx rx;
  panonav_can_rx_init(&rx, PANONAV_CAN_DEFAULT_BASE_ID, 100);
  for (uint16_t n = 1; n <= PANONAV_CAN_MAX_SECTORS; ++n) {
    const auto scan = make_scan(n, fd, static_cast<uint8_t>(n), 1000u * n);
    const auto frames = encode(tx, scan);
    const size_t per = fd ? 30 : 2;
    ASSERT_EQ(frames.size(), 1 + (n + per - 1) / per) << "n=" << n;
    EXPECT_EQ(frames[0].len, 8);
    for (size_t f = 1; f < frames.size(); ++f) ASSERT_EQ(frames[f].len, fd ? 64 : 8);
    int last = -100;
    for (const auto& f : frames) last = panonav_can_rx_feed(&rx, &f, n, nullptr);
    ASSERT_EQ(last, PANONAV_CAN_RX_SCAN) << "n=" << n;
    EXPECT_EQ(rx.scan.header.count, n);
    EXPECT_EQ(rx.scan.header.sequence, scan.header.sequence);
    EXPECT_EQ(rx.scan.header.timestamp_ms, scan.header.timestamp_ms);
    EXPECT_EQ(rx.scan.header.flags, scan.header.flags);
    for (uint16_t i = 0; i < n; ++i) {
      ASSERT_EQ(rx.scan.sectors[i].range_cm, scan.sectors[i].range_cm) << n << "/" << i;
      ASSERT_EQ(rx.scan.sectors[i].state, scan.sectors[i].state) << n << "/" << i;
    }
  }
  EXPECT_EQ(rx.counters.accepted, PANONAV_CAN_MAX_SECTORS);
  EXPECT_EQ(rx.counters.crc + rx.counters.mixed + rx.counters.sequence, 0u);
}

INSTANTIATE_TEST_SUITE_P(Sizes, RoundTrip, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? "CanFd64" : "Classic8";
                         });

TEST(RoundTrip, IdsFollowTheConfiguredBase) {
  panonav_can_tx tx;
  panonav_can_tx_init(&tx, 0x123);
  const auto frames = encode(tx, make_scan(5, false, 1, 1));
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].id, 0x124u);
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i].id, 0x125u);
  EXPECT_EQ(encode(tx, make_scan(5, true, 2, 2))[1].id, 0x126u);
}

TEST(RoundTrip, ExtremeRangesAndStates) {
  panonav_can_tx tx;
  panonav_can_tx_init(&tx, PANONAV_CAN_DEFAULT_BASE_ID);
  panonav_can_scan s{};
  s.header = {7, 0, 3, PANONAV_CAN_TIMESTAMP_MASK};
  s.sectors[0] = {0, PANONAV_CAN_STATE_UNKNOWN};
  s.sectors[1] = {PANONAV_CAN_RANGE_MAX_CM, PANONAV_CAN_STATE_OBSTACLE};
  s.sectors[2] = {1, PANONAV_CAN_STATE_FREE};
  const auto frames = encode(tx, s);
  ASSERT_EQ(frames.size(), 3u);
  panonav_can_scan_data d;
  ASSERT_EQ(panonav_can_decode_scan_data(PANONAV_CAN_DEFAULT_BASE_ID, &frames[1], &d), 0);
  EXPECT_EQ(d.sectors[1].range_cm, PANONAV_CAN_RANGE_MAX_CM);
  EXPECT_EQ(d.sectors[1].state, PANONAV_CAN_STATE_OBSTACLE);
  ASSERT_EQ(panonav_can_decode_scan_data(PANONAV_CAN_DEFAULT_BASE_ID, &frames[2], &d), 0);
  EXPECT_EQ(d.sectors[0].range_cm, 1);
  EXPECT_EQ(d.sectors[1].range_cm, 0) << "unused slot is zero";
  uint8_t counter;
  panonav_can_scan_header h;
  ASSERT_EQ(panonav_can_decode_scan_header(PANONAV_CAN_DEFAULT_BASE_ID, &frames[0], &counter, &h),
            0);
  EXPECT_EQ(h.timestamp_ms, PANONAV_CAN_TIMESTAMP_MASK);
}

TEST(RoundTrip, StatusFrame) {
  panonav_can_tx tx;
  panonav_can_tx_init(&tx, PANONAV_CAN_DEFAULT_BASE_ID);
  for (uint8_t health = 0; health <= PANONAV_CAN_HEALTH_KNOWN_MASK; ++health) {
    panonav_can_status in{0, health, static_cast<uint16_t>(1000 + health), health};
    panonav_can_frame f;
    ASSERT_EQ(panonav_can_encode_status(&tx, &in, &f), 0);
    uint8_t counter;
    panonav_can_status out{};
    ASSERT_EQ(panonav_can_decode_status(PANONAV_CAN_DEFAULT_BASE_ID, &f, &counter, &out), 0);
    EXPECT_EQ(counter, health & 0x0F) << "the counter rolls per message";
    EXPECT_EQ(out.version, PANONAV_CAN_PROTOCOL_VERSION);
    EXPECT_EQ(out.health, health);
    EXPECT_EQ(out.latency_ms, 1000 + health);
    EXPECT_EQ(out.last_sequence, health);
  }
}

TEST(RoundTrip, RangeConversionRoundsAndSaturates) {
  EXPECT_EQ(panonav_can_range_cm(1.234f), 123);
  EXPECT_EQ(panonav_can_range_cm(1.235f), 124);
  EXPECT_EQ(panonav_can_range_cm(-1.0f), 0);
  EXPECT_EQ(panonav_can_range_cm(0.0f / 0.0f), 0);
  EXPECT_EQ(panonav_can_range_cm(1e9f), PANONAV_CAN_RANGE_MAX_CM);
  EXPECT_EQ(panonav_can_range_cm(163.829f), 16383);
}

TEST(RoundTrip, EncoderRefusesBadScans) {
  panonav_can_tx tx;
  panonav_can_tx_init(&tx, PANONAV_CAN_DEFAULT_BASE_ID);
  panonav_can_frame out[PANONAV_CAN_MAX_SECTORS + 1];
  size_t n = 99;
  auto s = make_scan(10, false, 1, 1);
  s.header.count = 0;
  EXPECT_EQ(panonav_can_encode_scan(&tx, &s, out, 200, &n), PANONAV_CAN_ERR_ARG);
  EXPECT_EQ(n, 0u);
  s.header.count = PANONAV_CAN_MAX_SECTORS + 1;
  EXPECT_EQ(panonav_can_encode_scan(&tx, &s, out, 200, &n), PANONAV_CAN_ERR_ARG);
  s.header.count = 10;
  EXPECT_EQ(panonav_can_encode_scan(&tx, &s, out, 5, &n), PANONAV_CAN_ERR_SPACE);
  s.sectors[3].state = 3;
  EXPECT_EQ(panonav_can_encode_scan(&tx, &s, out, 200, &n), PANONAV_CAN_ERR_ARG);
  s.sectors[3].state = 0;
  s.sectors[4].range_cm = PANONAV_CAN_RANGE_MAX_CM + 1;
  EXPECT_EQ(panonav_can_encode_scan(&tx, &s, out, 200, &n), PANONAV_CAN_ERR_ARG);
  s.sectors[4].range_cm = 0;
  s.header.flags = 0x4;
  EXPECT_EQ(panonav_can_encode_scan(&tx, &s, out, 200, &n), PANONAV_CAN_ERR_ARG);
}

}  // namespace
