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
  # The built-in intersection's static objects, cut out as a site engineer
  # would (README: "A new site"): four light poles, four building walls, and
  # four trees (trunk, and the swaying crown above head height).
  static_boxes:
    - {min: [10.55, -5.45, -1.0], max: [11.45, -4.55, 6.0]}    # poles
    - {min: [18.55, -5.45, -1.0], max: [19.45, -4.55, 6.0]}
    - {min: [10.55, 4.55, -1.0], max: [11.45, 5.45, 6.0]}
    - {min: [18.55, 4.55, -1.0], max: [19.45, 5.45, 6.0]}
    - {min: [-5.5, -12.5, -1.0], max: [10.5, -11.5, 9.0]}     # walls
    - {min: [20.5, -12.5, -1.0], max: [40.5, -11.5, 9.0]}
    - {min: [-5.5, 11.5, -1.0], max: [10.5, 12.5, 9.0]}
    - {min: [20.5, 11.5, -1.0], max: [40.5, 12.5, 9.0]}
    - {min: [4.55, -9.95, -1.0], max: [5.45, -9.05, 3.0]}     # tree trunks
    - {min: [25.55, -9.95, -1.0], max: [26.45, -9.05, 3.0]}
    - {min: [4.55, 9.05, -1.0], max: [5.45, 9.95, 3.0]}
    - {min: [26.55, 9.05, -1.0], max: [27.45, 9.95, 3.0]}
    - {min: [2.65, -11.85, 2.3], max: [7.35, -7.15, 8.0]}     # tree crowns
    - {min: [23.65, -11.85, 2.3], max: [28.35, -7.15, 8.0]}
    - {min: [2.65, 7.15, 2.3], max: [7.35, 11.85, 8.0]}
    - {min: [24.65, 7.15, 2.3], max: [29.35, 11.85, 8.0]}

tracking:
  # The built-in intersection's lanes and their direction of travel (README,
  # "Lanes"): the heading of a vehicle that has not moved yet. The junction
  # (x 11.5-20, y -5-5), where traffic turns, is not mapped.
  lanes:
    - {vertices: [[-20, -5], [11.5, -5], [11.5, 0], [-20, 0]], heading_deg: 0}   # main road west, +x, with its bike lane
    - {vertices: [[-20, 0], [11.5, 0], [11.5, 5], [-20, 5]], heading_deg: 180}   # main road west, -x, with its bike lane
    - {vertices: [[20, -5], [60, -5], [60, 0], [20, 0]], heading_deg: 0}   # main road east, +x
    - {vertices: [[20, 0], [60, 0], [60, 5], [20, 5]], heading_deg: 180}   # main road east, -x
    - {vertices: [[11.5, 5], [15, 5], [15, 45], [11.5, 45]], heading_deg: -90}   # side road north, southbound
    - {vertices: [[15, 5], [17.8, 5], [17.8, 45], [15, 45]], heading_deg: 90}   # side road north, northbound
    - {vertices: [[17.8, 5], [20, 5], [20, 45], [17.8, 45]], heading_deg: -90}   # side road north, contraflow bike lane
    - {vertices: [[11.5, -45], [15, -45], [15, -5], [11.5, -5]], heading_deg: -90}   # side road south, southbound
    - {vertices: [[15, -45], [17.8, -45], [17.8, -5], [15, -5]], heading_deg: 90}   # side road south, northbound
    - {vertices: [[17.8, -45], [20, -45], [20, -5], [17.8, -5]], heading_deg: -90}   # side road south, contraflow bike lane
pipeline:
  deadline_ms: 100.0

dds:
  domain_id: 0
  publish_points: false    # raw points never leave the node unless this is true
