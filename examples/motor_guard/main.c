/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The motor controller's side of panonav, as firmware would use it (docs/PROTOCOL.md): frames
 * in, a limited speed command out, no heap, no floating point state beyond the guard's. Here
 * the frames come from a candump -L log (what `panonav replay` and the `log` CAN backend
 * write) on stdin instead of a CAN peripheral, and time is the log's own timestamps.
 *
 *   motor_guard_replay [V_MPS] < can.log
 *
 * Per accepted scan it prints the free distance ahead and the speed the guard allows for a
 * command of V_MPS (default 1.0) straight ahead; the last line is the final command, which the
 * daemon's STOP scan makes 0. Exit 1 if no scan was accepted.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "motor_guard.h"

static int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/* "(1797921649.228681) can0 302#A30A062200000000" (classic) or "ID##F<data>" (FD). */
static int parse_line(const char* line, panonav_can_frame* f, double* t_s) {
  const char* p = strchr(line, '(');
  if (p == NULL) return 0;
  *t_s = strtod(p + 1, NULL);
  p = strchr(p, ')');
  if (p == NULL) return 0;
  p = strchr(p + 2, ' '); /* past the interface name */
  if (p == NULL) return 0;
  char* end = NULL;
  f->id = (uint32_t)strtoul(p + 1, &end, 16);
  if (end == NULL || *end != '#') return 0;
  p = end + 1;
  if (*p == '#') p += 2; /* FD: "##" and one flags digit */
  f->len = 0;
  while (hex_digit(p[0]) >= 0 && hex_digit(p[1]) >= 0 && f->len < PANONAV_CAN_FD_LEN) {
    f->data[f->len++] = (uint8_t)(hex_digit(p[0]) * 16 + hex_digit(p[1]));
    p += 2;
  }
  return 1;
}

int main(int argc, char** argv) {
  const float v_cmd = argc > 1 ? strtof(argv[1], NULL) : 1.0f;
  panonav_guard_config cfg;
  panonav_guard_default_config(&cfg);
  static panonav_guard guard; /* static: firmware keeps it out of the stack */
  if (panonav_guard_init(&guard, &cfg) != PANONAV_CAN_OK) return 2;
  char line[512];
  double t0 = -1.0;
  uint32_t now_ms = 0;
  unsigned scans = 0;
  float v_out = 0.0f, omega_out = 0.0f;
  while (fgets(line, sizeof line, stdin) != NULL) {
    panonav_can_frame f;
    double t_s = 0.0;
    if (!parse_line(line, &f, &t_s)) continue;
    if (t0 < 0.0) t0 = t_s;
    now_ms = (uint32_t)((t_s - t0) * 1000.0);
    if (panonav_guard_on_frame(&guard, &f, now_ms) != PANONAV_CAN_RX_SCAN) continue;
    ++scans;
    panonav_guard_limit(&guard, v_cmd, 0.0f, now_ms, &v_out, &omega_out);
    printf("scan %u at %u ms: free ahead %.2f m, allowed %.2f m/s of %.2f\n", scans,
           (unsigned)now_ms, (double)panonav_guard_free_m(&guard, 1.0f, now_ms), (double)v_out,
           (double)v_cmd);
  }
  panonav_guard_limit(&guard, v_cmd, 0.0f, now_ms, &v_out, &omega_out);
  printf("final command: %.2f m/s after %u scans\n", (double)v_out, scans);
  return scans > 0 ? 0 : 1;
}
