# A straight two-lane road across the field of view: cars both ways, a truck,
# a motorcycle overtaking. The simplest tracking case.
name: straight_road
seed: 101
duration_s: 10
sensor: {preset: e1r}
mounting: {height: 5.9, pitch_deg: 20, roll_deg: 180, yaw_deg: 0}
effects: {range_noise_m: 0.02, dropout: 0.005, rolling_shutter: true}
static:
  poles: [{x: 6, y: -5, radius: 0.12, height: 6}]
# The site's road map, merged into the daemon's config by tools/accuracy.py:
# a two-lane road along x, driving on the right.
site:
  tracking:
    lanes:
      - {vertices: [[-20, -3.5], [60, -3.5], [60, 0], [-20, 0]], heading_deg: 0}   # main road, +x
      - {vertices: [[-20, 0], [60, 0], [60, 3.5], [-20, 3.5]], heading_deg: 180}   # main road, -x
actors:
  - {id: 1, class: car, speed: 10, waypoints: [[-10, -1.75], [45, -1.75]]}
  - {id: 2, class: car, speed: 9, waypoints: [[45, 1.75], [-10, 1.75]]}
  - {id: 3, class: truck, start_s: 1.5, speed: 7, waypoints: [[45, 1.75], [-15, 1.75]]}
  - {id: 4, class: motorcycle, start_s: 2.5, speed: 14, waypoints: [[-10, -1.75], [50, -1.75]]}
  - {id: 5, class: car, start_s: 4.0, speed: 11, waypoints: [[-10, -1.75], [50, -1.75]]}
