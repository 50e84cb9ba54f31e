# Replays a capture (tcpdump/Wireshark, pcap or pcapng) through the same decoder
# as the live sensor, as fast as possible and without shedding, records every
# object list, and ends after the last frame: for scripts and evaluations.
#   roadside-tracker --config config/example-pcap-replay.yaml
# (run from the repository root: paths are relative to the working directory)

source:
  type: pcap
  family: ouster
  metadata: ../shared/data/ouster-sdk/OS-1-128_v2.3.0_1024x10.json
  pcap: ../shared/data/ouster-sdk/OS-1-128_v2.3.0_1024x10_lb_n3.pcap
  port: 7502                     # destination-port filter; 0 = every UDP packet
  replay_speed: 0                # 1 = as recorded, 2 = twice as fast, 0 = as fast as possible
  loop: false

# The OS-1-128 capture was taken on a car, not a pole: an upright sensor 2 m up.
mounting:
  height: 2.0
  roll_deg: 0.0
  pitch_deg: 0.0
  yaw_deg: 0.0

preprocess:
  fov_deg: 360.0
  max_range: 40.0

pipeline:
  shedding: none                 # offline: lose no frame

output:
  jsonl: replay-objects.jsonl
