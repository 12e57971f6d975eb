health:
  stall_ms: 0100
  latency_budget_ms: 09
realtime:
  cpu_affinity: [01, 2]
