# SPDX-License-Identifier: Apache-2.0
# panonav daemon configuration (`panonav run --config config/panonav.yaml`). Every key is
# optional and shown here with its default unless noted; docs/CONFIG.md explains each one.
# Unknown keys and bad values are refused with the key's path. Integers are plain decimal (a
# leading zero, '+', 1e3 or 0x.. are refused: 0100 would be octal to YAML 1.1), except
# can.base_id, which also takes hex. SIGTERM, SIGINT and SIGHUP stop the daemon with the STOP
# scan last; SIGUSR1 logs the statistics (docs/CONFIG.md, "Signals").

camera:
  backend: v4l2              # v4l2 | libcamera | replay (folder of PNG/JPEG) | recording
  device: /dev/video0        # prefer /dev/v4l/by-id/... : it survives re-enumeration
  format: yuyv               # rgb24 | yuyv | nv12 | mjpeg
  width: 1920
  height: 960
  buffers: 4
  timeout_ms: 500            # no frame for this long: camera fault, fail-safe scans
  filter: auto               # resize to the model input: auto | area | bilinear | bicubic

model:
  path: models/room-lite.safetensors
  threads: 2                 # engine threads, the inference thread included
  precision: fp32            # fp32 | int8; must match the weight file

mount:                       # the camera in the robot frame (REP 103: x forward, y left, z up)
  height_m: 0.5              # lens centre above the floor
  roll_deg: 0.0
  pitch_deg: 0.0             # positive tips the camera's forward axis down
  yaw_deg: 0.0               # positive turns it to the left
  offset_x_m: 0.0
  offset_y_m: 0.0

sectors:
  count: 72                  # 5 degree sectors; sector 0 straight ahead, counter-clockwise
  min_obstacle_height_m: 0.05
  robot_height_m: 1.0
  floor_tolerance_m: 0.05
  max_range_m: 10.0
  percentile: 5.0
  min_valid_pixels: 20
  min_obstacle_pixels: 3
  min_floor_pixels: 3
  temporal_alpha: 1.0        # 1: no smoothing across frames
  floor_label: 9
  ceiling_label: 4
  # footprint: [[0.3, 0.25], [-0.3, 0.25], [-0.3, -0.25], [0.3, -0.25]]   # ranges become clearance

can:
  backend: socketcan         # socketcan | log (candump -L file at log_path)
  interface: can0
  base_id: 0x300             # hex or decimal; STATUS at base+0, scans at base+1..3
  fd: false
  queue_frames: 1024
  tx_timeout_ms: 50          # sends failing for longer than this: bus fault
  status_hz: 10              # heartbeat rate

health:
  latency_budget_ms: 0       # camera-to-CAN latency above this sets the latency bit; 0: off
  stall_ms: 2000             # no scan for this long: latency bit, systemd watchdog starves

logging:
  stats_period_s: 10         # fps, drops, latency p50/p99/max; 0: off

realtime:
  mlockall: false
  sched_fifo_priority: 0     # 1..99 runs every thread SCHED_FIFO (needs CAP_SYS_NICE)
  # cpu_affinity: [2, 3]
