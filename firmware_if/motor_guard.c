/* SPDX-License-Identifier: Apache-2.0 */
#include "motor_guard.h"

#include <string.h>

#define GUARD_PI 3.14159265358979f

void panonav_guard_default_config(panonav_guard_config* cfg) {
  if (cfg == NULL) return;
  cfg->base_id = PANONAV_CAN_DEFAULT_BASE_ID;
  cfg->decel_mps2 = 0.5f;
  cfg->reaction_s = 0.1f;
  cfg->margin_m = 0.35f;
  cfg->cone_half_angle_rad = 20.0f * GUARD_PI / 180.0f;
  cfg->scan_timeout_ms = 200;
  cfg->status_timeout_ms = 500;
  cfg->assembly_timeout_ms = 100;
  cfg->fault_mask = PANONAV_CAN_HEALTH_CAMERA | PANONAV_CAN_HEALTH_INFERENCE |
                    PANONAV_CAN_HEALTH_LATENCY | PANONAV_CAN_HEALTH_BUS;
}

int panonav_guard_init(panonav_guard* g, const panonav_guard_config* cfg) {
  if (g == NULL || cfg == NULL) return PANONAV_CAN_ERR_ARG;
  if (!(cfg->decel_mps2 > 0.0f) || !(cfg->reaction_s >= 0.0f) || !(cfg->margin_m >= 0.0f) ||
      !(cfg->cone_half_angle_rad >= 0.0f) || cfg->scan_timeout_ms == 0) {
    return PANONAV_CAN_ERR_ARG;
  }
  memset(g, 0, sizeof(*g));
  g->cfg = *cfg;
  panonav_can_rx_init(&g->rx, cfg->base_id, cfg->assembly_timeout_ms);
  return PANONAV_CAN_OK;
}

static float absf(float x) {
  return x < 0.0f ? -x : x;
}

/* Newton's method: libm is not part of the freestanding subset the firmware may rely on. */
static float sqrt_pos(float x) {
  float r;
  int i;
  if (!(x > 0.0f)) return 0.0f;
  r = x > 1.0f ? x : 1.0f;
  for (i = 0; i < 30; ++i) r = 0.5f * (r + x / r);
  return r;
}

/* Angular distance in [0, pi] between two angles in [0, 2 pi). */
static float angle_between(float a, float b) {
  float d = absf(a - b);
  return d > GUARD_PI ? 2.0f * GUARD_PI - d : d;
}

/* Nearest free distance over the sectors overlapping the cone around `heading`; unknown
 * sectors count as zero, never as free. */
static uint16_t free_in_cone(const panonav_can_scan* s, float heading, float half_angle) {
  float step = 2.0f * GUARD_PI / (float)s->header.count;
  uint16_t best = PANONAV_CAN_RANGE_MAX_CM;
  uint16_t i;
  for (i = 0; i < s->header.count; ++i) {
    const panonav_can_sector* sec = &s->sectors[i];
    if (angle_between((float)i * step, heading) > half_angle + 0.5f * step) continue;
    if (sec->state == PANONAV_CAN_STATE_UNKNOWN) return 0;
    if (sec->range_cm < best) best = sec->range_cm;
  }
  return best;
}

int panonav_guard_on_frame(panonav_guard* g, const panonav_can_frame* frame, uint32_t now_ms) {
  panonav_can_status status;
  int rc;
  if (g == NULL || frame == NULL) return PANONAV_CAN_ERR_ARG;
  rc = panonav_can_rx_feed(&g->rx, frame, now_ms, &status);
  if (rc == PANONAV_CAN_RX_STATUS) {
    g->status_seen = true;
    g->status_ms = now_ms;
    g->health = status.health;
  } else if (rc == PANONAV_CAN_RX_SCAN) {
    const panonav_can_scan* s = &g->rx.scan;
    if ((s->header.flags & PANONAV_CAN_SCAN_FLAG_STOP) != 0u) {
      g->scan_valid = false;
    } else {
      g->free_forward_cm = free_in_cone(s, 0.0f, g->cfg.cone_half_angle_rad);
      g->free_backward_cm = free_in_cone(s, GUARD_PI, g->cfg.cone_half_angle_rad);
      g->scan_valid = true;
      g->scan_ms = now_ms;
    }
  } else if (rc < 0 &&
             panonav_can_message_of(g->cfg.base_id, frame->id) != (int)PANONAV_CAN_MSG_STATUS) {
    /* A corrupt, mixed or stale scan frame: what we hold may no longer be the truth. */
    g->scan_valid = false;
  } else if (rc < 0) {
    g->status_seen = false;
  }
  return rc;
}

float panonav_guard_free_m(const panonav_guard* g, float v, uint32_t now_ms) {
  if (g == NULL || !g->scan_valid) return 0.0f;
  if (now_ms - g->scan_ms > g->cfg.scan_timeout_ms) return 0.0f;
  if (g->cfg.status_timeout_ms != 0u &&
      (!g->status_seen || now_ms - g->status_ms > g->cfg.status_timeout_ms)) {
    return 0.0f;
  }
  if ((g->health & g->cfg.fault_mask) != 0u) return 0.0f;
  return (float)(v < 0.0f ? g->free_backward_cm : g->free_forward_cm) / 100.0f;
}

float panonav_guard_stopping_speed(const panonav_guard_config* cfg, float free_m) {
  float d, at;
  if (cfg == NULL) return 0.0f;
  d = free_m - cfg->margin_m;
  if (!(d > 0.0f)) return 0.0f;
  /* Positive root of v^2/(2a) + v t - d = 0. */
  at = cfg->decel_mps2 * cfg->reaction_s;
  return sqrt_pos(at * at + 2.0f * cfg->decel_mps2 * d) - at;
}

void panonav_guard_limit(const panonav_guard* g, float v, float omega, uint32_t now_ms,
                         float* v_out, float* omega_out) {
  float free_m, vmax;
  if (v_out == NULL || omega_out == NULL) return;
  *v_out = 0.0f;
  *omega_out = 0.0f;
  if (g == NULL || !g->scan_valid || v != v || omega != omega) return;
  if (now_ms - g->scan_ms > g->cfg.scan_timeout_ms) return;
  free_m = panonav_guard_free_m(g, v, now_ms);
  if (free_m <= 0.0f) return;
  vmax = panonav_guard_stopping_speed(&g->cfg, free_m);
  *v_out = absf(v) <= vmax ? v : (v < 0.0f ? -vmax : vmax);
  /* Turning on the spot sweeps no new floor for a round base centred on the camera, so the
   * turn rate passes while perception is trusted. */
  *omega_out = omega;
}
