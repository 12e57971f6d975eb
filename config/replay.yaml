# SPDX-License-Identifier: Apache-2.0
# The daemon on the shipped sample frames, on any machine: no camera, no CAN interface.
# From the repository root:  build/bin/panonav run --config config/replay.yaml
# Frames come from data/scenes (looped at 10 FPS), CAN frames go to out/run/can.log in
# candump -L format (`log2asc`, `canplayer` read it); a stats line every second. Stop with
# Ctrl-C: the STOP scan is the log's last frame. Paths are relative to the working directory.
# Every key is explained in docs/CONFIG.md; config/panonav.yaml is the robot's configuration.

camera:
  backend: replay            # a folder of PNG/JPEG frames, in name order
  device: data/scenes
  loop: true                 # the eight frames again and again, until stopped
  pacing: realtime
  fps: 10
  timeout_ms: 500

model:
  path: models/room-lite-int8.safetensors
  precision: int8
  threads: 2

mount:
  height_m: 0.5

can:
  backend: log
  log_path: out/run/can.log
  interface: can0            # the name written into each log line

logging:
  stats_period_s: 1
