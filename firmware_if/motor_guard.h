/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Reference consumer of protocol v1 (the "motor guard"): limits a commanded forward speed v
 * and turn rate omega of a differential-drive base by the free distance in the direction of
 * travel. Fail-safe: until a complete valid scan has arrived, after any rejected scan frame,
 * after a stop scan, when scans or heartbeats time out, or when the heartbeat reports a fault
 * in fault_mask, there is no free space and the output is (0, 0).
 */
#ifndef PANONAV_MOTOR_GUARD_H
#define PANONAV_MOTOR_GUARD_H

#include "panonav_can.h"
#include "scan_assembler.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  uint32_t base_id;
  float decel_mps2;           /* braking deceleration the base can always achieve */
  float reaction_s;           /* time from command to braking: travelled at full speed */
  float margin_m;             /* kept between the robot's centre and the obstacle at rest */
  float cone_half_angle_rad;  /* sectors overlapping this cone around travel are considered */
  uint32_t scan_timeout_ms;   /* no accepted scan for longer than this: stop */
  uint32_t status_timeout_ms; /* no heartbeat for longer than this: stop; 0 disables */
  uint32_t assembly_timeout_ms;
  uint8_t fault_mask; /* PANONAV_CAN_HEALTH_* bits that mean stop */
} panonav_guard_config;

typedef struct {
  panonav_guard_config cfg;
  panonav_can_rx rx;
  bool scan_valid;
  uint32_t scan_ms;
  bool status_seen;
  uint32_t status_ms;
  uint8_t health;
  /* Free distance ahead and behind, taken from the last accepted scan. */
  uint16_t free_forward_cm;
  uint16_t free_backward_cm;
} panonav_guard;

/* Defaults: 0.5 m/s^2, 0.1 s, 0.35 m, 20 degrees, 200 ms scans, 500 ms heartbeats. */
void panonav_guard_default_config(panonav_guard_config* cfg);
/* PANONAV_CAN_ERR_ARG when a value is unusable (non-positive deceleration, ...). */
int panonav_guard_init(panonav_guard* g, const panonav_guard_config* cfg);
/* Feeds one received frame; returns what panonav_can_rx_feed returned. */
int panonav_guard_on_frame(panonav_guard* g, const panonav_can_frame* frame, uint32_t now_ms);
/* Free distance in metres in the direction of v's sign (forward for v >= 0) at now_ms, 0 when
 * there is no valid free space. */
float panonav_guard_free_m(const panonav_guard* g, float v, uint32_t now_ms);
/* The limited command. */
void panonav_guard_limit(const panonav_guard* g, float v, float omega, uint32_t now_ms,
                         float* v_out, float* omega_out);
/* Largest speed that stops within `free_m`: v*reaction + v^2/(2*decel) <= free_m - margin. */
float panonav_guard_stopping_speed(const panonav_guard_config* cfg, float free_m);

#ifdef __cplusplus
}
#endif

#endif /* PANONAV_MOTOR_GUARD_H */
