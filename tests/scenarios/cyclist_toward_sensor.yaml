# A cyclist rides straight toward the sensor (the paper's one misclassification:
# seen head-on, a cyclist is short like a pedestrian), then turns off.
name: cyclist_toward_sensor
seed: 505
duration_s: 10
sensor: {preset: e1r}
# The site's road map, merged into the daemon's config by tools/accuracy.py:
# a two-lane road along x from 8 m on, driving on the right; the turn near the sensor is not mapped.
site:
  tracking:
    lanes:
      - {vertices: [[8, -3.5], [60, -3.5], [60, 0], [8, 0]], heading_deg: 0}   # +x
      - {vertices: [[8, 0], [60, 0], [60, 3.5], [8, 3.5]], heading_deg: 180}   # -x, towards the sensor
actors:
  - {id: 1, class: cyclist, speed: 4.5, turn_radius: 3, waypoints: [[32, 0.5], [6, 0.5], [4, -10]]}
  - {id: 2, class: pedestrian, start_s: 1.0, speed: 1.2, waypoints: [[10, 7], [20, 7]]}
