# Five pedestrians walk together along the sidewalk and split at the corner:
# three go on, two turn and cross the road (tests merged then separating clusters).
name: pedestrian_group_split
seed: 404
duration_s: 15
sensor: {preset: e1r}
# The site's road map, merged into the daemon's config by tools/accuracy.py:
# a one-way street along x.
site:
  tracking:
    lanes:
      - {vertices: [[-20, -3.5], [60, -3.5], [60, 3.5], [-20, 3.5]], heading_deg: 0}   # one way, +x
actors:
  - {id: 1, class: pedestrian, speed: 1.3, waypoints: [[3.5, -6.0], [28, -6.0]]}
  - {id: 2, class: pedestrian, speed: 1.3, waypoints: [[3.5, -7.2], [28, -7.2]]}
  - {id: 3, class: pedestrian, speed: 1.3, waypoints: [[2.0, -6.6], [26.5, -6.6]]}
  - {id: 4, class: pedestrian, speed: 1.3, turn_radius: 0.8, waypoints: [[5.0, -5.4], [14.8, -5.4], [14.8, 8]]}
  - {id: 5, class: pedestrian, speed: 1.3, turn_radius: 0.8, waypoints: [[5.0, -6.6], [16.0, -6.6], [16.0, 8]]}
  - {id: 6, class: car, start_s: 7.0, speed: 8, waypoints: [[-10, 1.75], [45, 1.75]]}
