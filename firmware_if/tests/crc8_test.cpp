// SPDX-License-Identifier: Apache-2.0
// CRC-8 SAE J1850 against the check values published for it (AUTOSAR CRC library
// specification, and the CRC catalogue's CRC-8/SAE-J1850: check 0x4B).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

extern "C" {
#include "panonav_can.h"
}

namespace {

uint8_t crc(const std::vector<uint8_t>& bytes) {
  return panonav_can_crc8(PANONAV_CAN_CRC_START, bytes.data(), bytes.size());
}

TEST(Crc8J1850, CheckValue123456789) {
  const char* s = "123456789";
  EXPECT_EQ(
      panonav_can_crc8(PANONAV_CAN_CRC_START, reinterpret_cast<const uint8_t*>(s), std::strlen(s)),
      0x4B);
}

// The AUTOSAR SWS CRC Library table for Crc_CalculateCRC8.
TEST(Crc8J1850, AutosarTable) {
  EXPECT_EQ(crc({0x00, 0x00, 0x00, 0x00}), 0x59);
  EXPECT_EQ(crc({0xF2, 0x01, 0x83}), 0x37);
  EXPECT_EQ(crc({0x0F, 0xAA, 0x00, 0x55}), 0x79);
  EXPECT_EQ(crc({0x00, 0xFF, 0x55, 0x11}), 0xB8);
  EXPECT_EQ(crc({0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}), 0xCB);
  EXPECT_EQ(crc({0x92, 0x6B, 0x55}), 0x8C);
  EXPECT_EQ(crc({0xFF, 0xFF, 0xFF, 0xFF}), 0x74);
}

TEST(Crc8J1850, EmptyInputIsInitXorOut) {
  EXPECT_EQ(crc({}), 0x00);
}

TEST(Crc8J1850, ChainingEqualsOneCall) {
  const uint8_t a[] = {0x33, 0x22, 0x55, 0xAA};
  const uint8_t b[] = {0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
  uint8_t c = panonav_can_crc8(PANONAV_CAN_CRC_START, a, sizeof(a));
  EXPECT_EQ(panonav_can_crc8(c, b, sizeof(b)), 0xCB);
}

TEST(Crc8J1850, FrameCrcCoversMessageOffsetAndSkipsByteZero) {
  uint8_t data[8] = {0xAB, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<uint8_t> with_offset = {2, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(panonav_can_frame_crc(2, data, 8), crc(with_offset));
  EXPECT_NE(panonav_can_frame_crc(2, data, 8), panonav_can_frame_crc(3, data, 8));
}

}  // namespace
