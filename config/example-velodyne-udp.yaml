# A live Velodyne VLP-16 with its calibration file; the frame is cut behind the
# sensor so that the directional view in front is never split.

source:
  type: udp
  family: velodyne
  velodyne_model: VLP16
  metadata: /etc/roadside-tracker/VLP16db.yaml   # the sensor's calibration YAML
  port: 2368
  cut_azimuth_deg: 180.0

mounting:
  height: 4.5
  roll_deg: 0.0
  pitch_deg: 15.0
  yaw_deg: 0.0

preprocess:
  fov_deg: 120.0
  max_range: 30.0
