// SPDX-License-Identifier: Apache-2.0
// Scans and frame streams for the firmware_if tests.
#pragma once

#include <cstdint>
#include <vector>

extern "C" {
#include "panonav_can.h"
}

namespace panonav_test {

// Deterministic but varied sectors: every state, ranges across the full 14 bits.
inline panonav_can_scan make_scan(uint16_t count, bool fd, uint8_t sequence, uint32_t ts_ms) {
  panonav_can_scan s{};
  s.header.sequence = sequence;
  s.header.flags = fd ? PANONAV_CAN_SCAN_FLAG_FD : 0;
  s.header.count = count;
  s.header.timestamp_ms = ts_ms;
  uint32_t x = 0x12345u + count;
  for (uint16_t i = 0; i < count; ++i) {
    x = x * 1103515245u + 12345u;
    s.sectors[i].range_cm = static_cast<uint16_t>((x >> 8) % (PANONAV_CAN_RANGE_MAX_CM + 1));
    s.sectors[i].state = static_cast<uint8_t>((x >> 4) % 3);
  }
  return s;
}

inline std::vector<panonav_can_frame> encode(panonav_can_tx& tx, const panonav_can_scan& s) {
  std::vector<panonav_can_frame> frames(PANONAV_CAN_MAX_SECTORS + 1);
  size_t n = 0;
  int rc = panonav_can_encode_scan(&tx, &s, frames.data(), frames.size(), &n);
  frames.resize(rc == PANONAV_CAN_OK ? n : 0);
  return frames;
}

}  // namespace panonav_test
