// SPDX-License-Identifier: Apache-2.0
// The SocketCAN transmit queue drops whole oldest scans, never the newest.
#include <gtest/gtest.h>

#include "can/can_tx_queue.hpp"

namespace {

panonav::CanFrame tagged(std::uint32_t scan, std::uint8_t i) {
  panonav::CanFrame f;
  f.id = 0x300 + scan;
  f.len = 1;
  f.data[0] = i;
  return f;
}

void push_scan(panonav::CanTxQueue& q, std::uint32_t scan, int frames) {
  for (int i = 0; i < frames; ++i) q.push(tagged(scan, static_cast<std::uint8_t>(i)));
  q.end_of_scan();
}

TEST(CanTxQueue, FullQueueDropsTheOldestWholeScan) {
  panonav::CanTxQueue q(10);
  push_scan(q, 1, 4);
  push_scan(q, 2, 4);
  push_scan(q, 3, 4);  // needs 2 more slots: scan 1 goes entirely
  EXPECT_EQ(q.size(), 8u);
  EXPECT_EQ(q.scans_dropped(), 1u);
  EXPECT_EQ(q.frames_dropped(), 4u);
  EXPECT_EQ(q.front().id, 0x302u);
  EXPECT_EQ(q.front().data[0], 0);
}

TEST(CanTxQueue, DropOldestScanOnDemand) {
  panonav::CanTxQueue q(16);
  push_scan(q, 1, 3);
  push_scan(q, 2, 2);
  q.pop();  // one frame of scan 1 already sent
  EXPECT_EQ(q.drop_oldest_scan(), 2u);
  EXPECT_EQ(q.front().id, 0x302u);
  EXPECT_EQ(q.drop_oldest_scan(), 2u);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.drop_oldest_scan(), 0u);
  EXPECT_EQ(q.scans_dropped(), 2u);
}

TEST(CanTxQueue, ScanLargerThanQueueKeepsItsNewestFrames) {
  panonav::CanTxQueue q(4);
  push_scan(q, 1, 6);
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(q.front().data[0], 2);
  EXPECT_EQ(q.frames_dropped(), 2u);
}

TEST(CanTxQueue, OrderIsPreservedAcrossWrapAround) {
  panonav::CanTxQueue q(5);
  for (std::uint32_t s = 0; s < 20; ++s) {
    push_scan(q, s, 3);
    for (std::uint8_t i = 0; i < 3; ++i) {
      ASSERT_EQ(q.front().id, 0x300u + s);
      ASSERT_EQ(q.front().data[0], i);
      q.pop();
    }
    ASSERT_TRUE(q.empty());
  }
  EXPECT_EQ(q.scans_dropped(), 0u);
}

}  // namespace
