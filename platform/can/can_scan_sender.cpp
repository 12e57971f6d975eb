// SPDX-License-Identifier: Apache-2.0
#include "panonav/can_scan_sender.hpp"

#include <algorithm>
#include <cstring>
#include <numbers>
#include <string>

namespace panonav {

Status to_can_scan(const SectorScan& in, bool fd, panonav_can_scan& out) {
  if (in.count < 1 || in.count > static_cast<int>(PANONAV_CAN_MAX_SECTORS)) {
    return invalid_argument("CAN scan: sector count " + std::to_string(in.count) +
                            " is outside 1.." + std::to_string(PANONAV_CAN_MAX_SECTORS));
  }
  out.header.sequence = static_cast<std::uint8_t>(in.sequence & 0xFFu);
  out.header.flags = fd ? PANONAV_CAN_SCAN_FLAG_FD : 0;
  out.header.count = static_cast<std::uint16_t>(in.count);
  out.header.timestamp_ms =
      static_cast<std::uint32_t>((in.timestamp_ns / 1000000u) & PANONAV_CAN_TIMESTAMP_MASK);
  for (int i = 0; i < in.count; ++i) {
    const Sector& s = in.sectors[static_cast<size_t>(i)];
    panonav_can_sector& o = out.sectors[i];
    o.state = static_cast<std::uint8_t>(s.state);
    // A state we do not know how to send is sent as unknown: never as free.
    if (o.state > PANONAV_CAN_STATE_OBSTACLE) o.state = PANONAV_CAN_STATE_UNKNOWN;
    o.range_cm = panonav_can_range_cm(s.range_m);
  }
  return Status::ok();
}

void from_can_scan(const panonav_can_scan& in, SectorScan& out) {
  out.count = in.header.count;
  out.angle_increment_rad = 2.0f * std::numbers::pi_v<float> / static_cast<float>(in.header.count);
  out.sequence = in.header.sequence;
  out.timestamp_ns = static_cast<std::uint64_t>(in.header.timestamp_ms) * 1000000u;
  for (int i = 0; i < out.count; ++i) {
    out.sectors[static_cast<size_t>(i)].range_m =
        static_cast<float>(in.sectors[i].range_cm) / 100.0f;
    out.sectors[static_cast<size_t>(i)].state = static_cast<SectorState>(in.sectors[i].state);
  }
}

CanFrame to_can_frame(const panonav_can_frame& in) {
  CanFrame f;
  f.id = in.id;
  f.len = in.len;
  f.fd = in.len > 8;
  std::memcpy(f.data.data(), in.data, in.len);
  return f;
}

panonav_can_frame from_can_frame(const CanFrame& in) {
  panonav_can_frame f{};
  f.id = in.id;
  f.len = std::min<std::uint8_t>(in.len, PANONAV_CAN_FD_LEN);
  std::memcpy(f.data, in.data.data(), f.len);
  return f;
}

CanScanSender::CanScanSender(CanBus& bus, CanScanSenderOptions options)
    : bus_(bus), options_(options) {
  panonav_can_tx_init(&tx_, options.base_id);
}

Status CanScanSender::send_encoded(const panonav_can_scan& scan) {
  size_t n = 0;
  const int rc = panonav_can_encode_scan(&tx_, &scan, frames_.data(), frames_.size(), &n);
  if (rc != PANONAV_CAN_OK) {
    return internal_error("CAN scan: encoder refused the scan (code " + std::to_string(rc) + ")");
  }
  Status first_error;
  for (size_t i = 0; i < n; ++i) {
    Status s = bus_.send(to_can_frame(frames_[i]));
    if (!s.is_ok() && first_error.is_ok()) first_error = std::move(s);
  }
  bus_.end_of_scan();
  sent_any_ = true;
  return first_error;
}

Status CanScanSender::send(const SectorScan& scan) {
  PANONAV_RETURN_IF_ERROR(to_can_scan(scan, options_.fd, scan_));
  return send_encoded(scan_);
}

Status CanScanSender::send_status(std::uint8_t health, std::uint32_t latency_ms) {
  panonav_can_status st{};
  st.health = static_cast<std::uint8_t>(health & PANONAV_CAN_HEALTH_KNOWN_MASK);
  if (bus_.faulted()) st.health |= PANONAV_CAN_HEALTH_BUS;
  st.latency_ms = static_cast<std::uint16_t>(std::min<std::uint32_t>(latency_ms, 0xFFFFu));
  st.last_sequence = scan_.header.sequence;
  panonav_can_frame f;
  if (panonav_can_encode_status(&tx_, &st, &f) != PANONAV_CAN_OK) {
    return internal_error("CAN status: encoder refused the heartbeat");
  }
  return bus_.send(to_can_frame(f));
}

Status CanScanSender::send_stop() {
  panonav_can_scan stop{};
  stop.header.count = sent_any_ ? scan_.header.count : 1;
  stop.header.flags = static_cast<std::uint8_t>(PANONAV_CAN_SCAN_FLAG_STOP |
                                                (options_.fd ? PANONAV_CAN_SCAN_FLAG_FD : 0));
  // Newer than the last scan in both sequence and timestamp, or the receiver drops it as stale.
  stop.header.sequence = static_cast<std::uint8_t>(scan_.header.sequence + (sent_any_ ? 1 : 0));
  stop.header.timestamp_ms = (scan_.header.timestamp_ms + 1) & PANONAV_CAN_TIMESTAMP_MASK;
  scan_.header = stop.header;
  return send_encoded(stop);
}

}  // namespace panonav
