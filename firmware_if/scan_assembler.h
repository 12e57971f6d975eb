/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Receiving side of protocol v1: turns a stream of frames into whole, checked scans. A scan is
 * accepted only when its header and every data frame arrived in order, with consecutive
 * counters, the same sequence number, good CRCs, within the assembly timeout, and when it is
 * newer (sequence and timestamp) than the last scan accepted. Anything else drops the scan.
 */
#ifndef PANONAV_SCAN_ASSEMBLER_H
#define PANONAV_SCAN_ASSEMBLER_H

#include "panonav_can.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Non-negative results of panonav_can_rx_feed. */
#define PANONAV_CAN_RX_NONE 0    /* frame taken; no scan finished yet */
#define PANONAV_CAN_RX_SCAN 1    /* rx->scan now holds a complete scan */
#define PANONAV_CAN_RX_STATUS 2  /* *status was decoded */
#define PANONAV_CAN_RX_IGNORED 3 /* not one of our IDs */
/* Rejections beyond the decoder's PANONAV_CAN_ERR_*. */
#define PANONAV_CAN_ERR_SEQUENCE (-8) /* scan not newer than the last one: stale or replayed */
#define PANONAV_CAN_ERR_MIXED (-9)    /* frame from another scan, a gap, or no header */
#define PANONAV_CAN_ERR_TIMEOUT (-10) /* the scan in progress took too long */

typedef struct {
  uint32_t crc;
  uint32_t malformed; /* length, ID, reserved values, version */
  uint32_t sequence;
  uint32_t mixed;
  uint32_t timeout;
  uint32_t partial; /* a new header arrived before the previous scan finished */
  uint32_t accepted;
} panonav_can_rx_counters;

typedef struct {
  uint32_t base_id;
  uint32_t assembly_timeout_ms;
  bool in_progress;
  uint32_t started_ms;
  size_t frames;
  uint8_t next_index;
  uint8_t next_counter;
  bool have_last;
  uint8_t last_sequence;
  uint32_t last_timestamp_ms;
  panonav_can_rx_counters counters;
  /* Being assembled; complete and valid right after a PANONAV_CAN_RX_SCAN result, until the
   * next feed. */
  panonav_can_scan scan;
} panonav_can_rx;

void panonav_can_rx_init(panonav_can_rx* rx, uint32_t base_id, uint32_t assembly_timeout_ms);
/* Feeds one received frame; `status` may be NULL when the caller ignores heartbeats. */
int panonav_can_rx_feed(panonav_can_rx* rx, const panonav_can_frame* frame, uint32_t now_ms,
                        panonav_can_status* status);

#ifdef __cplusplus
}
#endif

#endif /* PANONAV_SCAN_ASSEMBLER_H */
