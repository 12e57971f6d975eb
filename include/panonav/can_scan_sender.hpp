// SPDX-License-Identifier: Apache-2.0
// Sends SectorScans and heartbeats over a CanBus in protocol v1 (docs/PROTOCOL.md; the C side is
// panonav_can.h of panonav::firmware_if, which a consumer of panonav::panonav gets with it).
// All frames live in the sender, sized at construction: sending allocates nothing.
#pragma once

#include <array>
#include <cstdint>

#include "panonav/can_bus.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"
#include "panonav_can.h"

namespace panonav {

struct CanScanSenderOptions {
  std::uint32_t base_id = PANONAV_CAN_DEFAULT_BASE_ID;
  bool fd = false;  // sectors in 64-byte CAN FD frames
};

// SectorScan -> protocol scan: ranges rounded to cm and saturated, states copied, sequence
// and timestamp (ms) reduced modulo their field widths. InvalidArgument for a bad count.
Status to_can_scan(const SectorScan& in, bool fd, panonav_can_scan& out);
// The other way, for receivers and tests: ranges in metres, increment 2 pi / count.
void from_can_scan(const panonav_can_scan& in, SectorScan& out);
CanFrame to_can_frame(const panonav_can_frame& in);
panonav_can_frame from_can_frame(const CanFrame& in);

class CanScanSender {
 public:
  CanScanSender(CanBus& bus, CanScanSenderOptions options);

  Status send(const SectorScan& scan);
  // `health` is PANONAV_CAN_HEALTH_* bits; the bus fault bit is added from the bus itself.
  Status send_status(std::uint8_t health, std::uint32_t latency_ms);
  // Final scan on shutdown: every sector unknown and the STOP flag, newer than the last scan.
  Status send_stop();

 private:
  Status send_encoded(const panonav_can_scan& scan);

  CanBus& bus_;
  CanScanSenderOptions options_;
  panonav_can_tx tx_{};
  panonav_can_scan scan_{};
  std::array<panonav_can_frame, PANONAV_CAN_MAX_SECTORS + 1> frames_{};
  bool sent_any_ = false;
};

}  // namespace panonav
