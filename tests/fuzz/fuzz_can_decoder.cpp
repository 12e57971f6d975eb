// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary frame streams into the protocol v1 decoders, the scan assembler
// and the motor guard. Input: repeated [selector][length][bytes...]; selector bits 0-1 pick the
// message offset (bit 2 an ID outside the block), the length byte is taken modulo 65.
// Beyond memory safety it checks the fail-safe invariants: the guard never commands more speed
// than asked for, and nothing moves without an accepted scan.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

extern "C" {
#include "motor_guard.h"
#include "panonav_can.h"
#include "scan_assembler.h"
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static panonav_guard guard;
  panonav_guard_config cfg;
  panonav_guard_default_config(&cfg);
  if (panonav_guard_init(&guard, &cfg) != PANONAV_CAN_OK) std::abort();
  std::size_t pos = 0;
  std::uint32_t now = 0;
  while (pos + 2 <= size) {
    const std::uint8_t sel = data[pos];
    const std::size_t len = data[pos + 1] % 65u;
    pos += 2;
    panonav_can_frame f{};
    f.id = cfg.base_id + (sel & 3u) + ((sel & 4u) != 0 ? 0x100u : 0u);
    f.len = static_cast<std::uint8_t>(len);
    const std::size_t take = len < size - pos ? len : size - pos;
    std::memcpy(f.data, data + pos, take);
    pos += take;
    now += sel >> 3;

    panonav_can_scan_header h;
    panonav_can_scan_data d;
    panonav_can_status st;
    std::uint8_t counter;
    (void)panonav_can_decode_scan_header(cfg.base_id, &f, &counter, &h);
    if (panonav_can_decode_scan_data(cfg.base_id, &f, &d) == PANONAV_CAN_OK &&
        d.sector_count > PANONAV_CAN_SECTORS_FD) {
      std::abort();
    }
    (void)panonav_can_decode_status(cfg.base_id, &f, &counter, &st);

    const int rc = panonav_guard_on_frame(&guard, &f, now);
    if (rc == PANONAV_CAN_RX_SCAN &&
        (guard.rx.scan.header.count == 0 || guard.rx.scan.header.count > PANONAV_CAN_MAX_SECTORS)) {
      std::abort();
    }
    float v = 0, w = 0;
    panonav_guard_limit(&guard, 2.0f, 1.0f, now, &v, &w);
    if (v > 2.0f || v < 0.0f) std::abort();
    if (!guard.scan_valid && (v != 0.0f || w != 0.0f)) std::abort();
    panonav_guard_limit(&guard, -2.0f, 1.0f, now, &v, &w);
    if (v < -2.0f || v > 0.0f) std::abort();
  }
  return 0;
}
