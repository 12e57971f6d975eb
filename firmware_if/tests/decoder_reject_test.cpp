// SPDX-License-Identifier: Apache-2.0
// The decoder and the scan assembler refuse what is corrupt, malformed, mixed or stale.
#include <gtest/gtest.h>

#include "scan_fixture.hpp"

extern "C" {
#include "scan_assembler.h"
}

namespace {

using panonav_test::encode;
using panonav_test::make_scan;
constexpr uint32_t kBase = PANONAV_CAN_DEFAULT_BASE_ID;

void reseal(panonav_can_frame& f) {
  f.data[0] = panonav_can_frame_crc(static_cast<uint8_t>(f.id - kBase), f.data, f.len);
}

int feed_all(panonav_can_rx& rx, const std::vector<panonav_can_frame>& frames, uint32_t now = 0) {
  int last = -100;
  for (const auto& f : frames) last = panonav_can_rx_feed(&rx, &f, now, nullptr);
  return last;
}

struct Decoders : ::testing::Test {
  void SetUp() override {
    panonav_can_tx_init(&tx, kBase);
    panonav_can_rx_init(&rx, kBase, 100);
  }
  panonav_can_tx tx;
  panonav_can_rx rx;
};

// CRC-8 with a degree-8 polynomial detects every single-bit error.
TEST_F(Decoders, EverySingleBitFlipIsRejected) {
  for (bool fd : {false, true}) {
    const auto frames = encode(tx, make_scan(40, fd, 1, 1));
    for (size_t fi = 0; fi < 2; ++fi) {
      for (size_t byte = 0; byte < frames[fi].len; ++byte) {
        for (int bit = 0; bit < 8; ++bit) {
          auto f = frames[fi];
          f.data[byte] ^= static_cast<uint8_t>(1u << bit);
          int rc;
          if (fi == 0) {
            uint8_t c;
            panonav_can_scan_header h;
            rc = panonav_can_decode_scan_header(kBase, &f, &c, &h);
          } else {
            panonav_can_scan_data d;
            rc = panonav_can_decode_scan_data(kBase, &f, &d);
          }
          ASSERT_EQ(rc, PANONAV_CAN_ERR_CRC)
              << "frame " << fi << " byte " << byte << " bit " << bit;
        }
      }
    }
  }
}

TEST_F(Decoders, WrongLengthAndId) {
  auto frames = encode(tx, make_scan(4, false, 1, 1));
  panonav_can_scan_data d;
  auto f = frames[1];
  f.len = 7;
  EXPECT_EQ(panonav_can_decode_scan_data(kBase, &f, &d), PANONAV_CAN_ERR_LENGTH);
  f = frames[1];
  f.id = kBase + PANONAV_CAN_MSG_SCAN_DATA_FD;  // classic bytes under the FD ID
  EXPECT_EQ(panonav_can_decode_scan_data(kBase, &f, &d), PANONAV_CAN_ERR_LENGTH);
  f.len = 64;
  EXPECT_EQ(panonav_can_decode_scan_data(kBase, &f, &d), PANONAV_CAN_ERR_CRC);
  f = frames[1];
  EXPECT_EQ(panonav_can_decode_scan_data(kBase + 1, &f, &d), PANONAV_CAN_ERR_ID);
  uint8_t c;
  panonav_can_scan_header h;
  EXPECT_EQ(panonav_can_decode_scan_header(kBase, &frames[1], &c, &h), PANONAV_CAN_ERR_ID);
  EXPECT_EQ(panonav_can_rx_feed(&rx, &frames[1], 0, nullptr), PANONAV_CAN_ERR_MIXED)
      << "data without a header";
  f.id = 0x7FF;
  EXPECT_EQ(panonav_can_rx_feed(&rx, &f, 0, nullptr), PANONAV_CAN_RX_IGNORED);
}

TEST_F(Decoders, ReservedValuesWithGoodCrc) {
  auto frames = encode(tx, make_scan(4, false, 1, 1));
  panonav_can_scan_data d;
  auto f = frames[1];
  f.data[5] |= 0xC0;  // state 3 in sector 0
  reseal(f);
  EXPECT_EQ(panonav_can_decode_scan_data(kBase, &f, &d), PANONAV_CAN_ERR_VALUE);
  f = frames[1];
  f.data[1] |= 0x10;
  reseal(f);
  EXPECT_EQ(panonav_can_decode_scan_data(kBase, &f, &d), PANONAV_CAN_ERR_VALUE);

  uint8_t c;
  panonav_can_scan_header h;
  for (uint16_t count : {0, 361, 0xFFFF}) {
    f = frames[0];
    f.data[3] = static_cast<uint8_t>(count & 0xFF);
    f.data[4] = static_cast<uint8_t>(count >> 8);
    reseal(f);
    EXPECT_EQ(panonav_can_decode_scan_header(kBase, &f, &c, &h), PANONAV_CAN_ERR_VALUE) << count;
  }
  f = frames[0];
  f.data[1] |= 0x40;  // unknown flag
  reseal(f);
  EXPECT_EQ(panonav_can_decode_scan_header(kBase, &f, &c, &h), PANONAV_CAN_ERR_VALUE);
}

TEST_F(Decoders, StatusVersionAndReservedBits) {
  panonav_can_status s{1, PANONAV_CAN_HEALTH_CAMERA, 30, 9};
  panonav_can_frame f;
  ASSERT_EQ(panonav_can_encode_status(&tx, &s, &f), 0);
  uint8_t c;
  panonav_can_status out;
  auto g = f;
  g.data[2] = 2;
  reseal(g);
  EXPECT_EQ(panonav_can_decode_status(kBase, &g, &c, &out), PANONAV_CAN_ERR_VERSION);
  g = f;
  g.data[3] = 0x80;
  reseal(g);
  EXPECT_EQ(panonav_can_decode_status(kBase, &g, &c, &out), PANONAV_CAN_ERR_VALUE);
  g = f;
  g.data[7] = 1;
  reseal(g);
  EXPECT_EQ(panonav_can_decode_status(kBase, &g, &c, &out), PANONAV_CAN_ERR_VALUE);
  s.health = 0x20;
  EXPECT_EQ(panonav_can_encode_status(&tx, &s, &f), PANONAV_CAN_ERR_ARG);
}

TEST_F(Decoders, MissingFrameDropsTheScan) {
  auto frames = encode(tx, make_scan(10, false, 1, 1));
  frames.erase(frames.begin() + 3);
  EXPECT_EQ(feed_all(rx, frames), PANONAV_CAN_ERR_MIXED);
  EXPECT_EQ(rx.counters.accepted, 0u);
  // The next whole scan is fine again.
  EXPECT_EQ(feed_all(rx, encode(tx, make_scan(10, false, 2, 2))), PANONAV_CAN_RX_SCAN);
}

TEST_F(Decoders, MissingLastFrameLeavesNoScan) {
  auto frames = encode(tx, make_scan(10, false, 1, 1));
  frames.pop_back();
  EXPECT_EQ(feed_all(rx, frames), PANONAV_CAN_RX_NONE);
  EXPECT_EQ(feed_all(rx, encode(tx, make_scan(10, false, 2, 2))), PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(rx.counters.partial, 1u);
}

TEST_F(Decoders, ReorderedFramesAreRejected) {
  auto frames = encode(tx, make_scan(10, false, 1, 1));
  std::swap(frames[2], frames[3]);
  EXPECT_EQ(feed_all(rx, frames), PANONAV_CAN_ERR_MIXED);
  EXPECT_EQ(rx.counters.accepted, 0u);
}

TEST_F(Decoders, DuplicatedFrameIsRejected) {
  auto frames = encode(tx, make_scan(10, false, 1, 1));
  frames.insert(frames.begin() + 2, frames[2]);
  EXPECT_EQ(feed_all(rx, frames), PANONAV_CAN_ERR_MIXED);
}

TEST_F(Decoders, FramesOfTwoScansAreNotMixed) {
  const auto a = encode(tx, make_scan(10, false, 1, 1));
  const auto b = encode(tx, make_scan(10, false, 2, 2));
  std::vector<panonav_can_frame> mixed(a.begin(), a.begin() + 3);
  mixed.insert(mixed.end(), b.begin() + 3, b.end());
  EXPECT_EQ(feed_all(rx, mixed), PANONAV_CAN_ERR_MIXED);
  EXPECT_EQ(rx.counters.accepted, 0u);
}

// A data frame of the same scan re-sent later (a stuck transmit buffer) has an old counter.
TEST_F(Decoders, CounterGapIsRejected) {
  auto frames = encode(tx, make_scan(10, false, 1, 1));
  frames[3].data[1] = static_cast<uint8_t>((frames[3].data[1] + 1) & 0x0F);
  reseal(frames[3]);
  EXPECT_EQ(feed_all(rx, frames), PANONAV_CAN_ERR_MIXED);
}

TEST_F(Decoders, ClassicDataUnderFdHeaderIsRejected) {
  const auto fd = encode(tx, make_scan(10, true, 1, 1));
  const auto classic = encode(tx, make_scan(10, false, 1, 1));
  std::vector<panonav_can_frame> frames = {fd[0], classic[1]};
  EXPECT_EQ(feed_all(rx, frames), PANONAV_CAN_ERR_MIXED);
}

TEST_F(Decoders, StaleAndReplayedScansAreRejected) {
  const auto first = encode(tx, make_scan(4, false, 10, 1000));
  ASSERT_EQ(feed_all(rx, first), PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(feed_all(rx, first), PANONAV_CAN_ERR_MIXED) << "replay: header refused, data orphaned";
  EXPECT_EQ(rx.counters.sequence, 1u);
  EXPECT_EQ(feed_all(rx, encode(tx, make_scan(4, false, 9, 2000))), PANONAV_CAN_ERR_MIXED)
      << "older sequence";
  EXPECT_EQ(feed_all(rx, encode(tx, make_scan(4, false, 11, 999))), PANONAV_CAN_ERR_MIXED)
      << "newer sequence but older timestamp";
  EXPECT_EQ(rx.counters.sequence, 3u);
  EXPECT_EQ(feed_all(rx, encode(tx, make_scan(4, false, 11, 1001))), PANONAV_CAN_RX_SCAN);
}

TEST_F(Decoders, SequenceAndTimestampWrapAround) {
  ASSERT_EQ(feed_all(rx, encode(tx, make_scan(4, false, 255, PANONAV_CAN_TIMESTAMP_MASK))),
            PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(feed_all(rx, encode(tx, make_scan(4, false, 0, 5))), PANONAV_CAN_RX_SCAN);
}

TEST_F(Decoders, SlowScanTimesOut) {
  const auto frames = encode(tx, make_scan(10, false, 1, 1));
  for (size_t i = 0; i + 1 < frames.size(); ++i) {
    ASSERT_EQ(panonav_can_rx_feed(&rx, &frames[i], 0, nullptr), PANONAV_CAN_RX_NONE);
  }
  EXPECT_EQ(panonav_can_rx_feed(&rx, &frames.back(), 101, nullptr), PANONAV_CAN_ERR_TIMEOUT);
  EXPECT_EQ(rx.counters.timeout, 1u);
}

TEST_F(Decoders, StatusFramesInterleaveWithScans) {
  auto frames = encode(tx, make_scan(10, false, 1, 1));
  panonav_can_status s{1, 0, 20, 1};
  panonav_can_frame st;
  ASSERT_EQ(panonav_can_encode_status(&tx, &s, &st), 0);
  frames.insert(frames.begin() + 2, st);
  panonav_can_status got{};
  int last = 0;
  int statuses = 0;
  for (const auto& f : frames) {
    last = panonav_can_rx_feed(&rx, &f, 0, &got);
    statuses += last == PANONAV_CAN_RX_STATUS;
  }
  EXPECT_EQ(last, PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(statuses, 1);
  EXPECT_EQ(got.latency_ms, 20);
}

}  // namespace
