# Occlusion: a truck in the near lane passes in front of a car in the far lane
# going the same way, hiding it for a few seconds.
name: truck_hides_car
seed: 303
duration_s: 12
sensor: {preset: e1r}
# The site's road map, merged into the daemon's config by tools/accuracy.py:
# a three-lane road along x: one lane -x, two lanes +x.
site:
  tracking:
    lanes:
      - {vertices: [[-20, -3.5], [60, -3.5], [60, 0], [-20, 0]], heading_deg: 180}   # -x
      - {vertices: [[-20, 0], [60, 0], [60, 3.5], [-20, 3.5]], heading_deg: 0}   # +x, near lane
      - {vertices: [[-20, 3.5], [60, 3.5], [60, 7], [-20, 7]], heading_deg: 0}   # +x, far lane
actors:
  - {id: 1, class: car, speed: 6, waypoints: [[-5, 5.25], [45, 5.25]]}
  - {id: 2, class: truck, size: [12, 2.5, 3.8], start_s: 0.0, speed: 7.5, waypoints: [[-15, 1.75], [50, 1.75]]}
  - {id: 3, class: car, start_s: 3.0, speed: 9, waypoints: [[45, -1.75], [-10, -1.75]]}
