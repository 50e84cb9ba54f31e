# A folder of PCD files played as frames (public roadside datasets such as
# TUMTraf or LUMPI ship decoded clouds, not packets). Points are in the sensor
# frame; set the mounting pose of the dataset's sensor.

source:
  type: pcd
  pcd_folder: /data/tumtraf/lidar_south    # .pcd files, played in name order
  pcd_rate_hz: 10                          # 0 = as fast as possible

mounting:
  height: 7.0
  roll_deg: 0.0
  pitch_deg: 10.0
  yaw_deg: 0.0

pipeline:
  shedding: none

output:
  jsonl: pcd-objects.jsonl
