# A wrong-way driver in the +x lane of a two-lane road, a pedestrian who
# crosses the road outside the crosswalk (and one on it: no event), and
# regular traffic.
name: traffic_wrong_way
seed: 304
duration_s: 16
sensor: {preset: e1r}
static:
  poles: [{x: 6, y: -5}]
site:
  tracking:
    lanes:
      - {vertices: [[-20, -3.5], [60, -3.5], [60, 0], [-20, 0]], heading_deg: 0}
      - {vertices: [[-20, 0], [60, 0], [60, 3.5], [-20, 3.5]], heading_deg: 180}
  traffic:
    intervals_s: [60]
    lines:
      - {name: eastbound, from: [15, -3.5], to: [15, 0], heading_deg: 0}
      - {name: westbound, from: [15, 0], to: [15, 3.5], heading_deg: 180}
    zones:
      - {name: eastbound_lane, kind: lane, directed: true, heading_deg: 0, vertices: [[4, -3.5], [28, -3.5], [28, 0], [4, 0]]}
      - {name: westbound_lane, kind: lane, directed: true, heading_deg: 180, vertices: [[4, 0], [28, 0], [28, 3.5], [4, 3.5]]}
      - {name: zebra, kind: crosswalk, vertices: [[9, -3.5], [12, -3.5], [12, 3.5], [9, 3.5]]}
actors:
  - {id: 1, class: car, speed: 10, waypoints: [[-5, -1.75], [45, -1.75]]}
  - {id: 2, class: car, start_s: 6.0, speed: 9, waypoints: [[40, -1.75], [-5, -1.75]]}    # wrong way
  - {id: 3, class: car, start_s: 1.0, speed: 9, waypoints: [[40, 1.75], [-5, 1.75]]}
  - {id: 4, class: pedestrian, start_s: 8.0, speed: 1.4, waypoints: [[20, -6], [20, 6]]}   # off the crosswalk
  - {id: 5, class: pedestrian, start_s: 9.5, speed: 1.4, waypoints: [[10.5, 6], [10.5, -6]]}  # on it
