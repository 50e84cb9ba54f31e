# A live Ouster sensor on a pole: the daemon as it runs on a node.
# Copy to /etc/roadside-tracker/roadside-tracker.yaml and adapt the marked lines.

node:
  id: pole-17-main-st            # ADAPT: the DDS key of everything this node publishes

source:
  type: udp
  family: ouster
  metadata: /etc/roadside-tracker/ouster-metadata.json   # ADAPT: the sensor's own metadata
  bind_address: 0.0.0.0
  port: 7502                     # the sensor's udp_port_lidar
  receive_buffer_bytes: 8388608  # absorbs bursts; the kernel may cap it (net.core.rmem_max)
  incomplete_frames: publish     # a frame with lost packets is tracked, and counted

# Measured on site (README: "Calibration of the mounting pose").
mounting:
  height: 5.9                    # ADAPT [m] sensor above the ground below it
  roll_deg: 180.0                # mounted upside down
  pitch_deg: 20.0                # looking down
  yaw_deg: 0.0

georef:
  latitude_deg: 53.523210        # ADAPT: WGS84 of the ground point below the sensor
  longitude_deg: -113.526300
  altitude_m: 668.0
  heading_deg: 35.0              # ADAPT: base +x axis, clockwise from north

preprocess:
  max_range: 30.0
  fov_deg: 120.0
  ground_z: 0.2
  # Static objects cut out of every frame (README: "A new site").
  static_boxes:
    - {min: [5.6, -5.4, -1.0], max: [6.4, -4.6, 7.0]}      # the opposite light pole
    - {min: [0.0, 9.7, -1.0], max: [20.0, 10.6, 4.0]}      # a building wall

tracking:
  # Deletion after 1 s where the sensor sees the road, 2 s behind occluders,
  # at once outside the map; no births inside occluded areas.
  areas:
    - kind: visible
      vertices: [[0, -15], [30, -15], [30, 15], [0, 15]]
    - kind: occluded
      vertices: [[12, 3], [20, 3], [20, 8], [12, 8]]       # behind the bus stop

pipeline:
  shedding: freshest
  deadline_ms: 100.0

dds:
  domain_id: 0
  publish_points: false          # raw points never leave the node

output:
  jsonl: ""                      # e.g. /var/lib/roadside-tracker/objects.jsonl
