# A queue at a red light: four cars on a lane across the view stop one behind
# the other at a stop line (y = 12), the light turns green at 13 s and they
# leave one after the other; two cars pass the other way meanwhile.
name: traffic_red_light
seed: 302
duration_s: 24
sensor: {preset: e1r}
static:
  poles: [{x: 11, y: 13}]
site:
  tracking:
    lanes:
      - {vertices: [[13.25, -45], [16.75, -45], [16.75, 45], [13.25, 45]], heading_deg: 90}   # towards the light (+y)
      - {vertices: [[16.75, -45], [20.25, -45], [20.25, 45], [16.75, 45]], heading_deg: -90}  # the other way
  traffic:
    intervals_s: [60]
    lines:
      - {name: stop_line, from: [13.25, 12], to: [16.75, 12], heading_deg: 90}
      - {name: southbound, from: [16.75, 0], to: [20.25, 0], heading_deg: -90}
    zones:
      - {name: queue_area, kind: stop_area, heading_deg: 90, vertices: [[13.25, -18], [16.75, -18], [16.75, 12], [13.25, 12]]}
      - {name: northbound_lane, kind: lane, directed: true, heading_deg: 90, vertices: [[13.25, -18], [16.75, -18], [16.75, 16], [13.25, 16]]}
      - {name: southbound_lane, kind: lane, directed: true, heading_deg: -90, vertices: [[16.75, -18], [20.25, -18], [20.25, 16], [16.75, 16]]}
actors:
  # Stop-line queue: fronts 0.25, 1.75, 1.75, 1.75 m apart (centres 9.5, 3.5, -2.5, -8.5).
  - {id: 1, class: car, speed: 8, waypoints: [[15, -35], {x: 15, y: 9.5, stop_s: 5.8}, [15, 40]]}
  - {id: 2, class: car, start_s: 1.5, speed: 8, waypoints: [[15, -35], {x: 15, y: 3.5, stop_s: 6.5}, [15, 40]]}
  - {id: 3, class: car, start_s: 3.0, speed: 8, waypoints: [[15, -35], {x: 15, y: -2.5, stop_s: 7.25}, [15, 40]]}
  - {id: 4, class: car, start_s: 4.5, speed: 8, waypoints: [[15, -35], {x: 15, y: -8.5, stop_s: 8.0}, [15, 40]]}
  - {id: 5, class: car, start_s: 2.0, speed: 10, waypoints: [[18.5, 35], [18.5, -35]]}
  - {id: 6, class: car, start_s: 9.0, speed: 9, waypoints: [[18.5, 35], [18.5, -35]]}
