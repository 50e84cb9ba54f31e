# A four-way junction 12-20 m ahead with turning traffic from every arm
# (left, right, straight on), for the turning-movement counts: an in-lane
# and an out-lane per arm, a count line at each stop line.
name: traffic_junction
seed: 301
duration_s: 24
sensor: {preset: e1r}
static:
  poles: [{x: 10, y: -5}, {x: 21.5, y: 5}]
site:
  tracking:
    lanes:
      - {vertices: [[-20, -3.5], [11.5, -3.5], [11.5, 0], [-20, 0]], heading_deg: 0}     # west arm, in (+x)
      - {vertices: [[-20, 0], [11.5, 0], [11.5, 3.5], [-20, 3.5]], heading_deg: 180}     # west arm, out
      - {vertices: [[20, -3.5], [60, -3.5], [60, 0], [20, 0]], heading_deg: 0}           # east arm, out
      - {vertices: [[20, 0], [60, 0], [60, 3.5], [20, 3.5]], heading_deg: 180}           # east arm, in (-x)
      - {vertices: [[11.5, 3.5], [15, 3.5], [15, 45], [11.5, 45]], heading_deg: -90}     # north arm, in
      - {vertices: [[15, 3.5], [20, 3.5], [20, 45], [15, 45]], heading_deg: 90}          # north arm, out
      - {vertices: [[11.5, -45], [15, -45], [15, -3.5], [11.5, -3.5]], heading_deg: -90} # south arm, out
      - {vertices: [[15, -45], [20, -45], [20, -3.5], [15, -3.5]], heading_deg: 90}      # south arm, in
  # The traffic stage's zones (docs/traffic.md), also the traffic evaluation's (tools/eval/traffic_accuracy.py).
  traffic:
    intervals_s: [60]
    lines:
      - {name: west_stop, from: [10, -3.5], to: [10, 0], heading_deg: 0}
      - {name: east_stop, from: [21.5, 0], to: [21.5, 3.5], heading_deg: 180}
      - {name: north_stop, from: [11.5, 5], to: [15, 5], heading_deg: -90}
      - {name: south_stop, from: [15, -5], to: [20, -5], heading_deg: 90}
    zones:
      - {name: west_in, kind: lane, directed: true, heading_deg: 0, vertices: [[2, -3.5], [11.5, -3.5], [11.5, 0], [2, 0]]}
      - {name: west_out, kind: lane, directed: true, heading_deg: 180, vertices: [[2, 0], [11.5, 0], [11.5, 3.5], [2, 3.5]]}
      - {name: east_out, kind: lane, directed: true, heading_deg: 0, vertices: [[20, -3.5], [28, -3.5], [28, 0], [20, 0]]}
      - {name: east_in, kind: lane, directed: true, heading_deg: 180, vertices: [[20, 0], [28, 0], [28, 3.5], [20, 3.5]]}
      - {name: north_in, kind: lane, directed: true, heading_deg: -90, vertices: [[11.5, 3.5], [15, 3.5], [15, 14], [11.5, 14]]}
      - {name: north_out, kind: lane, directed: true, heading_deg: 90, vertices: [[15, 3.5], [20, 3.5], [20, 14], [15, 14]]}
      - {name: south_out, kind: lane, directed: true, heading_deg: -90, vertices: [[11.5, -14], [15, -14], [15, -3.5], [11.5, -3.5]]}
      - {name: south_in, kind: lane, directed: true, heading_deg: 90, vertices: [[15, -14], [20, -14], [20, -3.5], [15, -3.5]]}
    approaches:
      - {name: west_left, origin: west_in, destination: north_out}
      - {name: west_straight, origin: west_in, destination: east_out}
      - {name: west_right, origin: west_in, destination: south_out}
      - {name: east_left, origin: east_in, destination: south_out}
      - {name: east_straight, origin: east_in, destination: west_out}
      - {name: east_right, origin: east_in, destination: north_out}
      - {name: north_left, origin: north_in, destination: east_out}
      - {name: north_straight, origin: north_in, destination: south_out}
      - {name: north_right, origin: north_in, destination: west_out}
      - {name: south_left, origin: south_in, destination: west_out}
      - {name: south_straight, origin: south_in, destination: north_out}
      - {name: south_right, origin: south_in, destination: east_out}
actors:
  - {id: 1, class: car, speed: 8, waypoints: [[-5, -1.75], [16.75, -1.75], [16.75, 35]]}               # west, left
  - {id: 2, class: car, start_s: 7.0, speed: 8, waypoints: [[40, 1.75], [-8, 1.75]]}                     # east, straight on
  - {id: 3, class: car, start_s: 3.0, speed: 9, waypoints: [[-5, -1.75], [40, -1.75]]}                   # west, straight on
  - {id: 4, class: car, start_s: 0.5, speed: 8, waypoints: [[13.25, 35], [13.25, 1.75], [-8, 1.75]]}     # north, right
  - {id: 5, class: car, start_s: 8.0, speed: 8, waypoints: [[40, 1.75], [16.75, 1.75], [16.75, 35]]}     # east, right
  - {id: 6, class: car, start_s: 6.5, speed: 8, waypoints: [[-5, -1.75], [13.25, -1.75], [13.25, -35]]}  # west, right
  - {id: 7, class: truck, start_s: 9.0, speed: 7, waypoints: [[17.5, -35], [17.5, 35]]}                  # south, straight on
  - {id: 8, class: car, start_s: 11.0, speed: 8, waypoints: [[13.25, 35], [13.25, -1.75], [40, -1.75]]}  # north, left
  - {id: 9, class: car, start_s: 15.0, speed: 8, waypoints: [[17.5, -35], [17.5, 1.75], [-8, 1.75]]}     # south, left
  - {id: 10, class: motorcycle, start_s: 13.0, speed: 10, waypoints: [[-5, -1.75], [40, -1.75]]}         # west, straight on
