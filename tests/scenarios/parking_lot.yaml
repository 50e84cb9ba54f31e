# A parking lot: two rows of cars parked nose to the sensor side (slots 2.5 m
# apart), one car leaving its slot and one
# searching and parking, pedestrians walking between the rows.
name: parking_lot
seed: 808
duration_s: 15
sensor: {preset: e1r}
ground: {slope_x: 0.01}
# The site's road map, merged into the daemon's config by tools/accuracy.py:
# the aisle; the parked rows are not lanes (a parked car's direction is not the site's).
site:
  tracking:
    lanes:
      - {vertices: [[10.5, -20], [15.5, -20], [15.5, 12], [10.5, 12]], heading_deg: 90}   # the one-way aisle between the rows
actors:
  - {id: 1, class: car, yaw_deg: 0, waypoints: [[8, -6]]}
  - {id: 2, class: car, yaw_deg: 0, waypoints: [[8, -3.5]]}
  - {id: 3, class: car, yaw_deg: 0, waypoints: [[8, 1.5]]}
  - {id: 4, class: car, yaw_deg: 0, waypoints: [[8, 4]]}
  - {id: 5, class: car, yaw_deg: 0, waypoints: [[18, -6]]}
  - {id: 6, class: car, yaw_deg: 0, waypoints: [[18, -1]]}
  - {id: 7, class: car, yaw_deg: 0, waypoints: [[18, 1.5]]}
  - {id: 8, class: truck, size: [6.5, 2.2, 2.8], yaw_deg: 0, waypoints: [[18.5, 5]]}
  - {id: 9, class: car, speed: 2.5, turn_radius: 4, accel: 0.8, waypoints: [[8, -0.9], [12.5, -0.9], [12.5, 12]]}   # leaving
  - {id: 10, class: car, start_s: 3.0, speed: 3.0, turn_radius: 4, accel: 0.8, waypoints: [[13, -16], [13, -3.5], [18, -3.5]]}  # parking
  - {id: 11, class: pedestrian, start_s: 2.0, speed: 1.2, waypoints: [[14.6, 8], [14.6, -10]]}
  - {id: 12, class: pedestrian, speed: 1.0, waypoints: [[10, -8.5], [24, -8.5]]}
