# Near misses staged on purpose: a cyclist crosses the path of a car about
# 1 s after it (a PET), a pedestrian crosses a car's path 0.6 s before it
# (a PET), and a car closes on one braking ahead of it (a TTC under 1.5 s).
name: traffic_near_misses
seed: 303
duration_s: 20
sensor: {preset: e1r}
static:
  poles: [{x: 8, y: -8}]
site:
  tracking:
    lanes:
      - {vertices: [[13.25, -45], [16.75, -45], [16.75, 45], [13.25, 45]], heading_deg: 90}
      - {vertices: [[21.25, -45], [24.75, -45], [24.75, 45], [21.25, 45]], heading_deg: 90}
  traffic:
    intervals_s: [60]
    lines:
      - {name: lane_a, from: [13.25, -4], to: [16.75, -4], heading_deg: 90}
      - {name: lane_b, from: [21.25, -4], to: [24.75, -4], heading_deg: 90}
    zones:
      - {name: road_a, kind: lane, directed: true, heading_deg: 90, vertices: [[13.25, -16], [16.75, -16], [16.75, 16], [13.25, 16]]}
      - {name: road_b, kind: lane, directed: true, heading_deg: 90, vertices: [[21.25, -16], [24.75, -16], [24.75, 16], [21.25, 16]]}
      - {name: bike_crossing, kind: crosswalk, vertices: [[6, -1], [26, -1], [26, 1], [6, 1]]}
actors:
  # PET: the car's centre passes y = 0 at 3.1 s; the cyclist's front reaches x = 15 about 1 s after the car's rear.
  - {id: 1, class: car, speed: 8, waypoints: [[15, -25], [15, 35]]}
  - {id: 2, class: cyclist, start_s: 2.6, speed: 5, waypoints: [[5, 0], [27, 0]]}
  # TTC: car 4 at 10 m/s closes on car 3, which brakes to a stop at y = 2; car 4 brakes hard 2.5 m behind it.
  - {id: 3, class: car, start_s: 6.0, speed: 6, waypoints: [[23, -20], {x: 23, y: 2, stop_s: 4}, [23, 35]]}
  - {id: 4, class: car, start_s: 7.0, speed: 10, decel: 6, waypoints: [[23, -30], {x: 23, y: -4.5, stop_s: 4.5, speed: 6}, [23, 35]]}
  # PET: a pedestrian on the crossing clears lane a 0.6 s before car 5 passes.
  - {id: 5, class: car, start_s: 13.0, speed: 10, waypoints: [[15, -30], [15, 35]]}
  - {id: 6, class: pedestrian, start_s: 10.0, speed: 1.5, waypoints: [[8, 0.5], [20, 0.5]]}
