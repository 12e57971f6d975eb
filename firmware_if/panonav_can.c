/* SPDX-License-Identifier: Apache-2.0 */
#include "panonav_can.h"

#include <string.h>

/* Bitwise rather than a table: 256 bytes of flash matter more on the motor controller than
 * the few hundred cycles per frame. */
uint8_t panonav_can_crc8(uint8_t crc, const uint8_t* data, size_t len) {
  uint8_t c = (uint8_t)(crc ^ 0xFFu);
  size_t i;
  for (i = 0; i < len; ++i) {
    int bit;
    c = (uint8_t)(c ^ data[i]);
    for (bit = 0; bit < 8; ++bit) {
      unsigned shifted = (unsigned)c << 1;
      c = (uint8_t)((c & 0x80u) != 0u ? shifted ^ 0x1Du : shifted);
    }
  }
  return (uint8_t)(c ^ 0xFFu);
}

/* The message offset goes into the CRC so a frame that arrives under the wrong ID (a
 * misconfigured base, a bit flip in the arbitration field) fails the check. */
uint8_t panonav_can_frame_crc(uint8_t msg, const uint8_t* data, size_t len) {
  uint8_t crc = panonav_can_crc8(PANONAV_CAN_CRC_START, &msg, 1);
  return len > 1 ? panonav_can_crc8(crc, data + 1, len - 1) : crc;
}

void panonav_can_tx_init(panonav_can_tx* tx, uint32_t base_id) {
  if (tx == NULL) return;
  memset(tx, 0, sizeof(*tx));
  tx->base_id = base_id;
}

int panonav_can_message_of(uint32_t base_id, uint32_t id) {
  if (id < base_id || id - base_id >= PANONAV_CAN_MSG_COUNT) return PANONAV_CAN_ERR_ID;
  return (int)(id - base_id);
}

size_t panonav_can_data_frames(uint16_t count, bool fd) {
  size_t per = fd ? PANONAV_CAN_SECTORS_FD : PANONAV_CAN_SECTORS_CLASSIC;
  if (count == 0 || count > PANONAV_CAN_MAX_SECTORS) return 0;
  return ((size_t)count + per - 1) / per;
}

uint16_t panonav_can_range_cm(float range_m) {
  if (!(range_m > 0.0f)) return 0; /* also catches NaN */
  if (range_m >= (float)PANONAV_CAN_RANGE_MAX_CM / 100.0f) return PANONAV_CAN_RANGE_MAX_CM;
  return (uint16_t)(range_m * 100.0f + 0.5f);
}

static uint8_t next_counter(panonav_can_tx* tx, uint8_t msg) {
  uint8_t c = tx->counter[msg];
  tx->counter[msg] = (uint8_t)((c + 1u) & PANONAV_CAN_COUNTER_MASK);
  return c;
}

static void seal(panonav_can_frame* f, uint8_t msg) {
  f->data[0] = panonav_can_frame_crc(msg, f->data, f->len);
}

static void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}

static uint16_t get_u16(const uint8_t* p) {
  return (uint16_t)(p[0] | (p[1] << 8));
}

int panonav_can_encode_scan(panonav_can_tx* tx, const panonav_can_scan* scan,
                            panonav_can_frame* out, size_t capacity, size_t* written) {
  const panonav_can_scan_header* h;
  bool fd;
  size_t frames, per, f, s;
  uint8_t data_msg;
  if (tx == NULL || scan == NULL || out == NULL || written == NULL) return PANONAV_CAN_ERR_ARG;
  *written = 0;
  h = &scan->header;
  if ((h->flags & ~(PANONAV_CAN_SCAN_FLAG_FD | PANONAV_CAN_SCAN_FLAG_STOP)) != 0u) {
    return PANONAV_CAN_ERR_ARG;
  }
  fd = (h->flags & PANONAV_CAN_SCAN_FLAG_FD) != 0u;
  frames = panonav_can_data_frames(h->count, fd);
  if (frames == 0) return PANONAV_CAN_ERR_ARG;
  if (capacity < frames + 1) return PANONAV_CAN_ERR_SPACE;
  for (s = 0; s < h->count; ++s) {
    if (scan->sectors[s].range_cm > PANONAV_CAN_RANGE_MAX_CM ||
        scan->sectors[s].state > PANONAV_CAN_STATE_OBSTACLE) {
      return PANONAV_CAN_ERR_ARG;
    }
  }

  memset(&out[0], 0, sizeof(out[0]));
  out[0].id = tx->base_id + PANONAV_CAN_MSG_SCAN_HEADER;
  out[0].len = PANONAV_CAN_CLASSIC_LEN;
  out[0].data[1] =
      (uint8_t)(next_counter(tx, PANONAV_CAN_MSG_SCAN_HEADER) | (uint8_t)(h->flags << 4));
  out[0].data[2] = h->sequence;
  put_u16(&out[0].data[3], h->count);
  out[0].data[5] = (uint8_t)(h->timestamp_ms & 0xFFu);
  out[0].data[6] = (uint8_t)((h->timestamp_ms >> 8) & 0xFFu);
  out[0].data[7] = (uint8_t)((h->timestamp_ms >> 16) & 0xFFu);
  seal(&out[0], PANONAV_CAN_MSG_SCAN_HEADER);

  data_msg = fd ? PANONAV_CAN_MSG_SCAN_DATA_FD : PANONAV_CAN_MSG_SCAN_DATA;
  per = fd ? PANONAV_CAN_SECTORS_FD : PANONAV_CAN_SECTORS_CLASSIC;
  for (f = 0; f < frames; ++f) {
    panonav_can_frame* o = &out[1 + f];
    size_t k;
    memset(o, 0, sizeof(*o));
    o->id = tx->base_id + data_msg;
    o->len = (uint8_t)(fd ? PANONAV_CAN_FD_LEN : PANONAV_CAN_CLASSIC_LEN);
    o->data[1] = next_counter(tx, data_msg);
    o->data[2] = h->sequence;
    o->data[3] = (uint8_t)f;
    for (k = 0; k < per; ++k) {
      size_t i = f * per + k;
      if (i >= h->count) break;
      put_u16(&o->data[PANONAV_CAN_DATA_PREFIX + k * PANONAV_CAN_SECTOR_BYTES],
              (uint16_t)(scan->sectors[i].range_cm |
                         (uint16_t)(scan->sectors[i].state << PANONAV_CAN_RANGE_BITS)));
    }
    seal(o, data_msg);
  }
  *written = frames + 1;
  return PANONAV_CAN_OK;
}

int panonav_can_encode_status(panonav_can_tx* tx, const panonav_can_status* status,
                              panonav_can_frame* out) {
  if (tx == NULL || status == NULL || out == NULL) return PANONAV_CAN_ERR_ARG;
  if ((status->health & ~PANONAV_CAN_HEALTH_KNOWN_MASK) != 0u) return PANONAV_CAN_ERR_ARG;
  memset(out, 0, sizeof(*out));
  out->id = tx->base_id + PANONAV_CAN_MSG_STATUS;
  out->len = PANONAV_CAN_CLASSIC_LEN;
  out->data[1] = next_counter(tx, PANONAV_CAN_MSG_STATUS);
  out->data[2] = PANONAV_CAN_PROTOCOL_VERSION; /* the sender speaks only this one */
  out->data[3] = status->health;
  put_u16(&out->data[4], status->latency_ms);
  out->data[6] = status->last_sequence;
  seal(out, PANONAV_CAN_MSG_STATUS);
  return PANONAV_CAN_OK;
}

static int check_frame(uint32_t base_id, const panonav_can_frame* f, uint8_t msg, uint8_t len) {
  if (f->id != base_id + msg) return PANONAV_CAN_ERR_ID;
  if (f->len != len) return PANONAV_CAN_ERR_LENGTH;
  if (f->data[0] != panonav_can_frame_crc(msg, f->data, f->len)) return PANONAV_CAN_ERR_CRC;
  return PANONAV_CAN_OK;
}

int panonav_can_decode_scan_header(uint32_t base_id, const panonav_can_frame* frame,
                                   uint8_t* counter, panonav_can_scan_header* out) {
  int rc;
  uint8_t flags;
  uint16_t count;
  if (frame == NULL || counter == NULL || out == NULL) return PANONAV_CAN_ERR_ARG;
  rc = check_frame(base_id, frame, PANONAV_CAN_MSG_SCAN_HEADER, PANONAV_CAN_CLASSIC_LEN);
  if (rc != PANONAV_CAN_OK) return rc;
  flags = (uint8_t)(frame->data[1] >> 4);
  count = get_u16(&frame->data[3]);
  if ((flags & ~(PANONAV_CAN_SCAN_FLAG_FD | PANONAV_CAN_SCAN_FLAG_STOP)) != 0u) {
    return PANONAV_CAN_ERR_VALUE;
  }
  if (count == 0 || count > PANONAV_CAN_MAX_SECTORS) return PANONAV_CAN_ERR_VALUE;
  *counter = (uint8_t)(frame->data[1] & PANONAV_CAN_COUNTER_MASK);
  out->sequence = frame->data[2];
  out->flags = flags;
  out->count = count;
  out->timestamp_ms =
      (uint32_t)frame->data[5] | ((uint32_t)frame->data[6] << 8) | ((uint32_t)frame->data[7] << 16);
  return PANONAV_CAN_OK;
}

int panonav_can_decode_scan_data(uint32_t base_id, const panonav_can_frame* frame,
                                 panonav_can_scan_data* out) {
  int rc;
  uint8_t msg, len, per, k;
  if (frame == NULL || out == NULL) return PANONAV_CAN_ERR_ARG;
  rc = panonav_can_message_of(base_id, frame->id);
  if (rc != (int)PANONAV_CAN_MSG_SCAN_DATA && rc != (int)PANONAV_CAN_MSG_SCAN_DATA_FD) {
    return PANONAV_CAN_ERR_ID;
  }
  msg = (uint8_t)rc;
  len =
      (uint8_t)(msg == PANONAV_CAN_MSG_SCAN_DATA_FD ? PANONAV_CAN_FD_LEN : PANONAV_CAN_CLASSIC_LEN);
  per = (uint8_t)(msg == PANONAV_CAN_MSG_SCAN_DATA_FD ? PANONAV_CAN_SECTORS_FD
                                                      : PANONAV_CAN_SECTORS_CLASSIC);
  rc = check_frame(base_id, frame, msg, len);
  if (rc != PANONAV_CAN_OK) return rc;
  if ((frame->data[1] & ~PANONAV_CAN_COUNTER_MASK) != 0u) return PANONAV_CAN_ERR_VALUE;
  for (k = 0; k < per; ++k) {
    uint16_t v = get_u16(&frame->data[PANONAV_CAN_DATA_PREFIX + k * PANONAV_CAN_SECTOR_BYTES]);
    uint8_t state = (uint8_t)(v >> PANONAV_CAN_RANGE_BITS);
    if (state > PANONAV_CAN_STATE_OBSTACLE) return PANONAV_CAN_ERR_VALUE;
    out->sectors[k].range_cm = (uint16_t)(v & PANONAV_CAN_RANGE_MAX_CM);
    out->sectors[k].state = state;
  }
  out->counter = frame->data[1];
  out->sequence = frame->data[2];
  out->frame_index = frame->data[3];
  out->sector_count = per;
  return PANONAV_CAN_OK;
}

int panonav_can_decode_status(uint32_t base_id, const panonav_can_frame* frame, uint8_t* counter,
                              panonav_can_status* out) {
  int rc;
  if (frame == NULL || counter == NULL || out == NULL) return PANONAV_CAN_ERR_ARG;
  rc = check_frame(base_id, frame, PANONAV_CAN_MSG_STATUS, PANONAV_CAN_CLASSIC_LEN);
  if (rc != PANONAV_CAN_OK) return rc;
  if ((frame->data[1] & ~PANONAV_CAN_COUNTER_MASK) != 0u || frame->data[7] != 0u) {
    return PANONAV_CAN_ERR_VALUE;
  }
  if (frame->data[2] != PANONAV_CAN_PROTOCOL_VERSION) return PANONAV_CAN_ERR_VERSION;
  if ((frame->data[3] & ~PANONAV_CAN_HEALTH_KNOWN_MASK) != 0u) return PANONAV_CAN_ERR_VALUE;
  *counter = frame->data[1];
  out->version = frame->data[2];
  out->health = frame->data[3];
  out->latency_ms = get_u16(&frame->data[4]);
  out->last_sequence = frame->data[6];
  return PANONAV_CAN_OK;
}
