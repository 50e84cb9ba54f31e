# The daemon for the live UDP figures (docs-draft/bench.md, "Live UDP"):
# roadside-udp-replay --scenario S2 sends to 127.0.0.1:17502. The crop boxes
# remove the facades of the benchmark's street canyon (bench_scenarios.cpp).
source:
  type: udp
  family: ouster
  metadata: /tmp/roadside-bench-s2-metadata.json
  bind_address: 127.0.0.1
  port: 17502
preprocess:
  static_boxes:
    - {min: [24.3, -17.7, -1.0], max: [25.7, 17.7, 21.0]}
    - {min: [3.3, -17.7, -1.0], max: [25.7, -16.3, 21.0]}
    - {min: [3.3, 16.3, -1.0], max: [25.7, 17.7, 21.0]}
dds:
  domain_id: 81
output:
  jsonl: /tmp/roadside-bench-live.jsonl
