# roadside-tracker: the embedded default configuration.
#
# This file is compiled into the daemon: `roadside-tracker` with no --config
# runs it. It replays the built-in simulated intersection through the same
# Ouster decoder as a real sensor, so it needs no sensor and no files.
# Every key not named here takes its default; `roadside-tracker --print-config`
# shows them all, and README.md has the full reference.

node:
  id: roadside-node-1

source:
  type: simulated          # simulated | udp | pcap | pcd
  family: ouster
  scenario: ""             # empty = the built-in intersection
  replay_speed: 1.0        # real time

# The paper's node: 5.9 m up, pitched 20 deg down, mounted upside down.
mounting:
  height: 5.9
  roll_deg: 180.0
  pitch_deg: 20.0
  yaw_deg: 0.0

georef:
  latitude_deg: 53.5232
  longitude_deg: -113.5263
  heading_deg: 0.0

preprocess:
  max_range: 30.0
  fov_deg: 120.0
  ground_z: 0.2
  voxel_leaf: 0.1

pipeline:
  deadline_ms: 100.0

dds:
  domain_id: 0
  publish_points: false    # raw points never leave the node unless this is true
