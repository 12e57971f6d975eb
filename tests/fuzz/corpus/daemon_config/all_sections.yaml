camera: {backend: recording, device: /tmp/r.raw, format: nv12, width: 1280, height: 640,
         buffers: 6, timeout_ms: 250, loop: true, pacing: fastest, fps: 15, filter: bicubic}
model: {path: m.safetensors, threads: 3, precision: int8, isa: scalar}
mount: {height_m: 0.42, roll_deg: 1.5, pitch_deg: -2, yaw_deg: 90, offset_x_m: 0.1, offset_y_m: -0.05}
sectors:
  count: 36
  min_obstacle_height_m: 0.08
  robot_height_m: 0.9
  floor_tolerance_m: 0.04
  max_range_m: 6
  percentile: 10
  min_valid_pixels: 30
  min_obstacle_pixels: 4
  min_floor_pixels: 5
  temporal_alpha: 0.5
  floor_label: 9
  ceiling_label: 4
  footprint: [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]
can: {backend: log, interface: can1, log_path: /tmp/x.log, base_id: 0x120, fd: true,
      queue_frames: 256, tx_timeout_ms: 0, status_hz: 20}
health: {latency_budget_ms: 80, stall_ms: 500}
logging: {stats_period_s: 2.5}
realtime: {mlockall: true, sched_fifo_priority: 50, cpu_affinity: [1, 3]}
