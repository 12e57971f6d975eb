camera: &cam {backend: replay, device: &dir frames, width: 640, height: 320}
model: {path: !!str 12, threads: !!int "2"}
sectors: {footprint: [&p [0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]], count: 36}
can: {backend: log, log_path: *dir, "base_id": 0x120}
