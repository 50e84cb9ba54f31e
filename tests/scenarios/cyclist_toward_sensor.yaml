# A cyclist rides straight toward the sensor (the paper's one misclassification:
# seen head-on, a cyclist is short like a pedestrian), then turns off.
name: cyclist_toward_sensor
seed: 505
duration_s: 10
sensor: {preset: e1r}
actors:
  - {id: 1, class: cyclist, speed: 4.5, turn_radius: 3, waypoints: [[32, 0.5], [6, 0.5], [4, -10]]}
  - {id: 2, class: pedestrian, start_s: 1.0, speed: 1.2, waypoints: [[10, 7], [20, 7]]}
