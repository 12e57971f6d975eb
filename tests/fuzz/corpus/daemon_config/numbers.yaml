can: {base_id: 0X1a0, status_hz: 1e1}
mount: {height_m: .5, pitch_deg: -0.0, yaw_deg: 5.}
sectors: {count: +5, max_range_m: 0x10, percentile: 1_0}
