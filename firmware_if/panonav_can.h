/* SPDX-License-Identifier: Apache-2.0 */
/*
 * panonav CAN protocol v1: the one source of truth shared by the daemon and the
 * motor-controller firmware. Freestanding C99: stdint, stddef, stdbool only, no allocation.
 * docs/PROTOCOL.md explains the layout with a worked example; firmware_if/panonav.dbc
 * describes the same bytes and a test keeps the three in step.
 *
 * Messages (IDs are base + offset so a robot can move the block to a free range):
 *   base+0 STATUS        8 bytes  heartbeat: protocol version, health bits, latency
 *   base+1 SCAN_HEADER   8 bytes  opens a scan: sequence, sector count, timestamp, flags
 *   base+2 SCAN_DATA     8 bytes  classic CAN: 2 sectors per frame
 *   base+3 SCAN_DATA_FD 64 bytes  CAN FD: 30 sectors per frame
 * Every frame: byte 0 is a CRC-8 (SAE J1850) over the message offset then bytes 1..len-1,
 * byte 1 low nibble is a rolling counter kept per message. Multi-byte fields are little-endian.
 */
#ifndef PANONAV_CAN_H
#define PANONAV_CAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PANONAV_CAN_PROTOCOL_VERSION 1u
#define PANONAV_CAN_DEFAULT_BASE_ID 0x300u

#define PANONAV_CAN_MSG_STATUS 0u
#define PANONAV_CAN_MSG_SCAN_HEADER 1u
#define PANONAV_CAN_MSG_SCAN_DATA 2u
#define PANONAV_CAN_MSG_SCAN_DATA_FD 3u
#define PANONAV_CAN_MSG_COUNT 4u

#define PANONAV_CAN_CLASSIC_LEN 8u
#define PANONAV_CAN_FD_LEN 64u
/* CRC, counter, sequence, frame index precede the sectors of a data frame. */
#define PANONAV_CAN_DATA_PREFIX 4u
#define PANONAV_CAN_SECTOR_BYTES 2u
#define PANONAV_CAN_SECTORS_CLASSIC 2u
#define PANONAV_CAN_SECTORS_FD 30u

#define PANONAV_CAN_MAX_SECTORS 360u
/* 14 bits of centimetres: 163.83 m, far beyond any indoor camera range. */
#define PANONAV_CAN_RANGE_BITS 14u
#define PANONAV_CAN_RANGE_MAX_CM 16383u
#define PANONAV_CAN_COUNTER_MASK 0x0Fu
/* The timestamp wraps after 2^24 ms (4.66 h); receivers compare it modulo 2^24. */
#define PANONAV_CAN_TIMESTAMP_MASK 0xFFFFFFu

/* Sector states; the values match panonav::SectorState. 3 is reserved and rejected. */
#define PANONAV_CAN_STATE_UNKNOWN 0u
#define PANONAV_CAN_STATE_FREE 1u
#define PANONAV_CAN_STATE_OBSTACLE 2u

/* Scan header flags (byte 1, high nibble). */
#define PANONAV_CAN_SCAN_FLAG_FD 0x1u   /* data follows as SCAN_DATA_FD frames */
#define PANONAV_CAN_SCAN_FLAG_STOP 0x2u /* final scan on shutdown: nothing is free */

/* Status health bits: a set bit is a fault. */
#define PANONAV_CAN_HEALTH_CAMERA 0x01u
#define PANONAV_CAN_HEALTH_INFERENCE 0x02u
#define PANONAV_CAN_HEALTH_LATENCY 0x04u /* frame-to-CAN latency over budget */
#define PANONAV_CAN_HEALTH_DEGRADED_MODEL 0x08u
#define PANONAV_CAN_HEALTH_BUS 0x10u /* sender saw bus-off or error passive */
#define PANONAV_CAN_HEALTH_KNOWN_MASK 0x1Fu

/* Return codes: 0 is success, negative values say what was wrong. */
#define PANONAV_CAN_OK 0
#define PANONAV_CAN_ERR_ARG (-1)     /* null pointer or value out of range */
#define PANONAV_CAN_ERR_ID (-2)      /* the frame's ID is not this message */
#define PANONAV_CAN_ERR_LENGTH (-3)  /* wrong data length for this message */
#define PANONAV_CAN_ERR_CRC (-4)     /* CRC mismatch */
#define PANONAV_CAN_ERR_VALUE (-5)   /* a field holds a reserved or impossible value */
#define PANONAV_CAN_ERR_VERSION (-6) /* protocol version this decoder does not speak */
#define PANONAV_CAN_ERR_SPACE (-7)   /* output buffer too small */

typedef struct {
  uint32_t id; /* 11-bit standard ID */
  uint8_t len; /* 8, or 64 for CAN FD data */
  uint8_t data[PANONAV_CAN_FD_LEN];
} panonav_can_frame;

typedef struct {
  uint16_t range_cm; /* 0..PANONAV_CAN_RANGE_MAX_CM */
  uint8_t state;     /* PANONAV_CAN_STATE_* */
} panonav_can_sector;

typedef struct {
  uint8_t sequence;      /* scan sequence number, modulo 256 */
  uint8_t flags;         /* PANONAV_CAN_SCAN_FLAG_* */
  uint16_t count;        /* sectors, 1..PANONAV_CAN_MAX_SECTORS; sector 0 faces forward */
  uint32_t timestamp_ms; /* sender clock, modulo 2^24 */
} panonav_can_scan_header;

typedef struct {
  panonav_can_scan_header header;
  panonav_can_sector sectors[PANONAV_CAN_MAX_SECTORS];
} panonav_can_scan;

typedef struct {
  uint8_t counter;
  uint8_t sequence;
  uint8_t frame_index;
  uint8_t sector_count; /* sectors this frame carries: 2 classic, 30 FD */
  panonav_can_sector sectors[PANONAV_CAN_SECTORS_FD];
} panonav_can_scan_data;

typedef struct {
  uint8_t version;       /* decoded; the encoder always writes PANONAV_CAN_PROTOCOL_VERSION */
  uint8_t health;        /* PANONAV_CAN_HEALTH_* */
  uint16_t latency_ms;   /* last frame's camera-to-CAN latency, saturated */
  uint8_t last_sequence; /* sequence of the last scan sent */
} panonav_can_status;

/* Sender state: the base ID and one rolling counter per message. */
typedef struct {
  uint32_t base_id;
  uint8_t counter[PANONAV_CAN_MSG_COUNT];
} panonav_can_tx;

/* CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xorout 0xFF). Chain calls by passing the previous
 * result as `crc`; start with PANONAV_CAN_CRC_START. */
#define PANONAV_CAN_CRC_START 0x00u
uint8_t panonav_can_crc8(uint8_t crc, const uint8_t* data, size_t len);
/* The CRC a frame of message `msg` carries in byte 0. */
uint8_t panonav_can_frame_crc(uint8_t msg, const uint8_t* data, size_t len);

void panonav_can_tx_init(panonav_can_tx* tx, uint32_t base_id);

/* Which message an ID is (PANONAV_CAN_MSG_*), or PANONAV_CAN_ERR_ID. */
int panonav_can_message_of(uint32_t base_id, uint32_t id);

/* Data frames a scan of `count` sectors needs (header not included), 0 for a bad count. */
size_t panonav_can_data_frames(uint16_t count, bool fd);

/* Encodes a whole scan: one SCAN_HEADER then its data frames, in order, into out[0..].
 * *written gets the number of frames. Unused sector slots of the last frame are zero. */
int panonav_can_encode_scan(panonav_can_tx* tx, const panonav_can_scan* scan,
                            panonav_can_frame* out, size_t capacity, size_t* written);
int panonav_can_encode_status(panonav_can_tx* tx, const panonav_can_status* status,
                              panonav_can_frame* out);

/* Decoders check ID, length, CRC and reserved values; the counter is reported, not judged. */
int panonav_can_decode_scan_header(uint32_t base_id, const panonav_can_frame* frame,
                                   uint8_t* counter, panonav_can_scan_header* out);
int panonav_can_decode_scan_data(uint32_t base_id, const panonav_can_frame* frame,
                                 panonav_can_scan_data* out);
int panonav_can_decode_status(uint32_t base_id, const panonav_can_frame* frame, uint8_t* counter,
                              panonav_can_status* out);

/* Centimetres for a range in metres: rounded, negative and NaN become 0, large saturate. */
uint16_t panonav_can_range_cm(float range_m);

#ifdef __cplusplus
}
#endif

#endif /* PANONAV_CAN_H */
