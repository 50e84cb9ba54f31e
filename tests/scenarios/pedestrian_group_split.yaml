# Five pedestrians walk together along the sidewalk and split at the corner:
# three go on, two turn and cross the road (tests merged then separating clusters).
name: pedestrian_group_split
seed: 404
duration_s: 15
sensor: {preset: e1r}
actors:
  - {id: 1, class: pedestrian, speed: 1.3, waypoints: [[4, -6.0], [14, -6.0], [28, -6.0]]}
  - {id: 2, class: pedestrian, speed: 1.3, waypoints: [[4.2, -6.8], [14.2, -6.8], [28.2, -6.8]]}
  - {id: 3, class: pedestrian, speed: 1.3, waypoints: [[3.4, -6.4], [13.4, -6.4], [27.4, -6.4]]}
  - {id: 4, class: pedestrian, speed: 1.3, turn_radius: 0.8, waypoints: [[4.8, -6.2], [14.8, -6.2], [14.8, 8]]}
  - {id: 5, class: pedestrian, speed: 1.3, turn_radius: 0.8, waypoints: [[5.3, -6.9], [15.5, -6.9], [15.5, 8]]}
  - {id: 6, class: car, start_s: 9.0, speed: 8, waypoints: [[-10, 1.75], [45, 1.75]]}
