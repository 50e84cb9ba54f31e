# Wind: tree crowns sway strongly and the pole shakes the sensor (pitch and
# roll, 2 m/s^2 peak at the head as in the paper's wind test). The static scene
# must not become tracks.
name: wind_shake
seed: 606
duration_s: 12
sensor: {preset: e1r}
effects:
  range_noise_m: 0.02
  dropout: 0.01
  rolling_shutter: true
  shake: {peak_accel: 2.0, pitch_hz: 1.3, roll_hz: 1.7}
static:
  poles: [{x: 8, y: -5}, {x: 16, y: 5}]
  walls: [{from: [2, -11], to: [30, -11], height: 6}]
  trees:
    - {x: 6, y: -8, crown_radius: 2.0, sway_amplitude: 0.6, sway_hz: 0.6}
    - {x: 12, y: -8.5, crown_radius: 2.2, sway_amplitude: 0.7, sway_hz: 0.5}
    - {x: 18, y: -8, crown_radius: 1.8, sway_amplitude: 0.6, sway_hz: 0.7}
    - {x: 10, y: 8, crown_radius: 2.0, sway_amplitude: 0.6, sway_hz: 0.55}
    - {x: 22, y: 8.5, crown_radius: 2.4, sway_amplitude: 0.8, sway_hz: 0.45}
# The site's road map, merged into the daemon's config by tools/accuracy.py:
# a two-lane road along x, driving on the right.
site:
  tracking:
    lanes:
      - {vertices: [[-20, -3.5], [60, -3.5], [60, 0], [-20, 0]], heading_deg: 0}   # +x
      - {vertices: [[-20, 0], [60, 0], [60, 4.5], [-20, 4.5]], heading_deg: 180}   # -x, with its bike lane
actors:
  - {id: 1, class: car, speed: 8, waypoints: [[-10, -1.75], [45, -1.75]]}
  - {id: 2, class: cyclist, start_s: 2.0, speed: 4, waypoints: [[40, 3.5], [-5, 3.5]]}
