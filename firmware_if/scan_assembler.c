/* SPDX-License-Identifier: Apache-2.0 */
#include "scan_assembler.h"

#include <string.h>

void panonav_can_rx_init(panonav_can_rx* rx, uint32_t base_id, uint32_t assembly_timeout_ms) {
  if (rx == NULL) return;
  memset(rx, 0, sizeof(*rx));
  rx->base_id = base_id;
  rx->assembly_timeout_ms = assembly_timeout_ms;
}

static int reject(panonav_can_rx* rx, int rc) {
  rx->in_progress = false;
  switch (rc) {
    case PANONAV_CAN_ERR_CRC:
      ++rx->counters.crc;
      break;
    case PANONAV_CAN_ERR_SEQUENCE:
      ++rx->counters.sequence;
      break;
    case PANONAV_CAN_ERR_MIXED:
      ++rx->counters.mixed;
      break;
    case PANONAV_CAN_ERR_TIMEOUT:
      ++rx->counters.timeout;
      break;
    default:
      ++rx->counters.malformed;
      break;
  }
  return rc;
}

/* Serial-number arithmetic (RFC 1982): b is newer than a when it is ahead by less than half
 * the range, so wrap-around is accepted and a replay from the past is not. */
static bool newer(uint32_t a, uint32_t b, uint32_t mask) {
  uint32_t d = (b - a) & mask;
  return d != 0u && d <= (mask >> 1);
}

static int on_header(panonav_can_rx* rx, const panonav_can_frame* frame, uint32_t now_ms) {
  uint8_t counter;
  panonav_can_scan_header h;
  int rc = panonav_can_decode_scan_header(rx->base_id, frame, &counter, &h);
  if (rx->in_progress) {
    ++rx->counters.partial;
    rx->in_progress = false;
  }
  if (rc != PANONAV_CAN_OK) return reject(rx, rc);
  if (rx->have_last &&
      (!newer(rx->last_sequence, h.sequence, 0xFFu) ||
       !newer(rx->last_timestamp_ms, h.timestamp_ms, PANONAV_CAN_TIMESTAMP_MASK))) {
    return reject(rx, PANONAV_CAN_ERR_SEQUENCE);
  }
  rx->scan.header = h;
  rx->frames = panonav_can_data_frames(h.count, (h.flags & PANONAV_CAN_SCAN_FLAG_FD) != 0u);
  rx->next_index = 0;
  rx->started_ms = now_ms;
  rx->in_progress = true;
  return PANONAV_CAN_RX_NONE;
}

static int on_data(panonav_can_rx* rx, const panonav_can_frame* frame, int msg) {
  panonav_can_scan_data d;
  size_t k, first;
  bool fd_frame = msg == (int)PANONAV_CAN_MSG_SCAN_DATA_FD;
  int rc = panonav_can_decode_scan_data(rx->base_id, frame, &d);
  if (rc != PANONAV_CAN_OK) return reject(rx, rc);
  if (!rx->in_progress || d.sequence != rx->scan.header.sequence ||
      fd_frame != ((rx->scan.header.flags & PANONAV_CAN_SCAN_FLAG_FD) != 0u) ||
      d.frame_index != rx->next_index || (rx->next_index > 0 && d.counter != rx->next_counter)) {
    return reject(rx, PANONAV_CAN_ERR_MIXED);
  }
  first = (size_t)d.frame_index * d.sector_count;
  for (k = 0; k < d.sector_count && first + k < rx->scan.header.count; ++k) {
    rx->scan.sectors[first + k] = d.sectors[k];
  }
  rx->next_counter = (uint8_t)((d.counter + 1u) & PANONAV_CAN_COUNTER_MASK);
  ++rx->next_index;
  if (rx->next_index < rx->frames) return PANONAV_CAN_RX_NONE;
  rx->in_progress = false;
  rx->have_last = true;
  rx->last_sequence = rx->scan.header.sequence;
  rx->last_timestamp_ms = rx->scan.header.timestamp_ms;
  ++rx->counters.accepted;
  return PANONAV_CAN_RX_SCAN;
}

int panonav_can_rx_feed(panonav_can_rx* rx, const panonav_can_frame* frame, uint32_t now_ms,
                        panonav_can_status* status) {
  int msg;
  if (rx == NULL || frame == NULL) return PANONAV_CAN_ERR_ARG;
  msg = panonav_can_message_of(rx->base_id, frame->id);
  if (msg < 0) return PANONAV_CAN_RX_IGNORED;
  if (msg == (int)PANONAV_CAN_MSG_STATUS) {
    uint8_t counter;
    panonav_can_status s;
    int rc = panonav_can_decode_status(rx->base_id, frame, &counter, &s);
    if (rc != PANONAV_CAN_OK) {
      /* A bad heartbeat says nothing about the scan in progress; count it only. */
      if (rc == PANONAV_CAN_ERR_CRC)
        ++rx->counters.crc;
      else
        ++rx->counters.malformed;
      return rc;
    }
    if (status != NULL) *status = s;
    return PANONAV_CAN_RX_STATUS;
  }
  if (rx->in_progress && now_ms - rx->started_ms > rx->assembly_timeout_ms) {
    reject(rx, PANONAV_CAN_ERR_TIMEOUT);
    if (msg != (int)PANONAV_CAN_MSG_SCAN_HEADER) return PANONAV_CAN_ERR_TIMEOUT;
  }
  if (msg == (int)PANONAV_CAN_MSG_SCAN_HEADER) return on_header(rx, frame, now_ms);
  return on_data(rx, frame, msg);
}
