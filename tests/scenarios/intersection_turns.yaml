# A four-way intersection 15 m ahead: left and right turns, a stop at the
# stop line, a straight crossing on the side road.
name: intersection_turns
seed: 202
duration_s: 15
sensor: {preset: e1r}
static:
  poles: [{x: 11, y: -5}, {x: 19, y: -5}, {x: 11, y: 5}, {x: 19, y: 5}]
# The site's road map, merged into the daemon's config by tools/accuracy.py:
# a four-way junction at x 11.5-20 (not mapped: traffic turns there), driving on the right.
site:
  tracking:
    lanes:
      - {vertices: [[-20, -3.5], [11.5, -3.5], [11.5, 0], [-20, 0]], heading_deg: 0}   # main road west of the junction, +x
      - {vertices: [[-20, 0], [11.5, 0], [11.5, 3.5], [-20, 3.5]], heading_deg: 180}   # main road west, -x
      - {vertices: [[20, -3.5], [60, -3.5], [60, 0], [20, 0]], heading_deg: 0}   # main road east, +x
      - {vertices: [[20, 0], [60, 0], [60, 3.5], [20, 3.5]], heading_deg: 180}   # main road east, -x
      - {vertices: [[11.5, 3.5], [15, 3.5], [15, 45], [11.5, 45]], heading_deg: -90}   # side road north, towards the junction
      - {vertices: [[15, 3.5], [20, 3.5], [20, 45], [15, 45]], heading_deg: 90}   # side road north, away (and its bike lane)
      - {vertices: [[11.5, -45], [15, -45], [15, -3.5], [11.5, -3.5]], heading_deg: -90}   # side road south, away from the junction
      - {vertices: [[15, -45], [20, -45], [20, -3.5], [15, -3.5]], heading_deg: 90}   # side road south, towards (and its bike lane)
actors:
  - {id: 1, class: car, speed: 9, waypoints: [[-10, -1.75], [16.75, -1.75], [16.75, 40]]}          # left turn
  - {id: 2, class: car, start_s: 4.5, speed: 9, waypoints: [[45, 1.75], [16.75, 1.75], [16.75, 40]]}  # right turn
  - {id: 3, class: car, start_s: 0.5, speed: 8, waypoints: [[13.25, 35], {x: 13.25, y: 6.5, stop_s: 3}, [13.25, -1.75], [-10, -1.75]]}  # stop, then right turn
  - {id: 4, class: cyclist, start_s: 1.0, speed: 5, waypoints: [[18.5, -30], [18.5, 30]]}
  - {id: 5, class: truck, start_s: 6.0, speed: 7, waypoints: [[-15, -1.75], [45, -1.75]]}
