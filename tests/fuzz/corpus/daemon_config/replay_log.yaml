camera: {backend: replay, device: data/scenes, loop: true, fps: 30}
model: {path: models/demo-lite-int8.safetensors, threads: 1, precision: int8}
can: {backend: log, log_path: out/can.log, status_hz: 20}
logging: {stats_period_s: 0.2}
