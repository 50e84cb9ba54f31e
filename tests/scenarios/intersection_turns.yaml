# A four-way intersection 15 m ahead: left and right turns, a stop at the
# stop line, a straight crossing on the side road.
name: intersection_turns
seed: 202
duration_s: 15
sensor: {preset: e1r}
static:
  poles: [{x: 11, y: -5}, {x: 19, y: -5}, {x: 11, y: 5}, {x: 19, y: 5}]
actors:
  - {id: 1, class: car, speed: 9, waypoints: [[-10, -1.75], [16.75, -1.75], [16.75, 40]]}          # left turn
  - {id: 2, class: car, start_s: 4.5, speed: 9, waypoints: [[45, 1.75], [16.75, 1.75], [16.75, 40]]}  # right turn
  - {id: 3, class: car, start_s: 0.5, speed: 8, waypoints: [[13.25, 35], {x: 13.25, y: 6.5, stop_s: 3}, [13.25, -1.75], [-10, -1.75]]}  # stop, then right turn
  - {id: 4, class: cyclist, start_s: 1.0, speed: 5, waypoints: [[18.5, -30], [18.5, 30]]}
  - {id: 5, class: truck, start_s: 6.0, speed: 7, waypoints: [[-15, -1.75], [45, -1.75]]}
