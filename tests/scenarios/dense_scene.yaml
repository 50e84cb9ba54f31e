# A dense scene: 54 actors at once -- a queue of cars in each lane of the main
# road, queues waiting on the side street and the vehicles that just crossed,
# three walking lanes 1.2 m apart on each sidewalk and the bike lanes -- to load the
# tracker and check culling. Physically consistent: no two actors ever
# overlap (roadside-sim refuses a scene where they do); one speed per lane.
name: dense_scene
seed: 707
duration_s: 10
sensor: {preset: e1r}
# The site's road map, merged into the daemon's config by tools/accuracy.py:
# a junction at x 11.5-18.5 (not mapped), driving on the right.
site:
  tracking:
    lanes:
      - {vertices: [[-30, -4.75], [11.5, -4.75], [11.5, 0], [-30, 0]], heading_deg: 0}   # main road west, +x, with the bike lane
      - {vertices: [[-30, 0], [11.5, 0], [11.5, 4.75], [-30, 4.75]], heading_deg: 180}   # main road west, -x, with the bike lane
      - {vertices: [[18.5, -4.75], [110, -4.75], [110, 0], [18.5, 0]], heading_deg: 0}   # main road east, +x
      - {vertices: [[18.5, 0], [110, 0], [110, 4.75], [18.5, 4.75]], heading_deg: 180}   # main road east, -x
      - {vertices: [[11.5, 4.75], [15, 4.75], [15, 80], [11.5, 80]], heading_deg: -90}   # side street north, towards the junction
      - {vertices: [[15, 4.75], [18.5, 4.75], [18.5, 80], [15, 80]], heading_deg: 90}   # side street north, away
      - {vertices: [[11.5, -80], [15, -80], [15, -4.75], [11.5, -4.75]], heading_deg: -90}   # side street south, away from the junction
      - {vertices: [[15, -80], [18.5, -80], [18.5, -4.75], [15, -4.75]], heading_deg: 90}   # side street south, towards
actors:
  - {id: 1, class: car, speed: 7, waypoints: [[30.0, -1.75], [105.0, -1.75]]}
  - {id: 2, class: car, speed: 7, waypoints: [[22.8, -1.75], [97.8, -1.75]]}
  - {id: 3, class: car, speed: 7, waypoints: [[15.6, -1.75], [90.6, -1.75]]}
  - {id: 4, class: truck, speed: 7, waypoints: [[5.7, -1.75], [80.7, -1.75]]}
  - {id: 5, class: car, speed: 7, waypoints: [[-4.2, -1.75], [70.8, -1.75]]}
  - {id: 6, class: car, speed: 7, waypoints: [[-11.4, -1.75], [63.6, -1.75]]}
  - {id: 7, class: car, speed: 7, waypoints: [[-18.6, -1.75], [56.4, -1.75]]}
  - {id: 8, class: car, speed: 7, waypoints: [[-25.8, -1.75], [49.2, -1.75]]}
  - {id: 9, class: car, speed: 6, waypoints: [[0.0, 1.75], [-75.0, 1.75]]}
  - {id: 10, class: car, speed: 6, waypoints: [[7.2, 1.75], [-67.8, 1.75]]}
  - {id: 11, class: car, speed: 6, waypoints: [[14.4, 1.75], [-60.6, 1.75]]}
  - {id: 12, class: car, speed: 6, waypoints: [[21.6, 1.75], [-53.4, 1.75]]}
  - {id: 13, class: car, speed: 6, waypoints: [[28.8, 1.75], [-46.2, 1.75]]}
  - {id: 14, class: truck, speed: 6, waypoints: [[38.7, 1.75], [-36.3, 1.75]]}
  - {id: 15, class: car, speed: 6, waypoints: [[48.6, 1.75], [-26.4, 1.75]]}
  - {id: 16, class: car, speed: 6, waypoints: [[55.8, 1.75], [-19.2, 1.75]]}
  - {id: 17, class: car, yaw_deg: 90, waypoints: [[16.75, -12.0]]}
  - {id: 18, class: car, yaw_deg: 90, waypoints: [[16.75, -18.5]]}
  - {id: 19, class: motorcycle, yaw_deg: 90, waypoints: [[16.75, -24.5]]}
  - {id: 20, class: car, yaw_deg: -90, waypoints: [[13.25, 12.0]]}
  - {id: 21, class: car, yaw_deg: -90, waypoints: [[13.25, 18.5]]}
  - {id: 22, class: motorcycle, yaw_deg: -90, waypoints: [[13.25, 24.5]]}
  - {id: 23, class: car, speed: 5, waypoints: [[16.75, 12.5], [16.75, 57.5]]}
  - {id: 24, class: motorcycle, speed: 5, waypoints: [[16.75, 19.5], [16.75, 64.5]]}
  - {id: 25, class: car, speed: 5, waypoints: [[16.75, 26.5], [16.75, 71.5]]}
  - {id: 26, class: car, speed: 5.5, waypoints: [[13.25, -12.5], [13.25, -57.5]]}
  - {id: 27, class: motorcycle, speed: 5.5, waypoints: [[13.25, -19.5], [13.25, -64.5]]}
  - {id: 28, class: car, speed: 5.5, waypoints: [[13.25, -26.5], [13.25, -71.5]]}
  - {id: 29, class: pedestrian, speed: 1.3, waypoints: [[2, 5.6], [22, 5.6]]}
  - {id: 30, class: pedestrian, speed: 1.3, waypoints: [[8, 5.6], [28, 5.6]]}
  - {id: 31, class: pedestrian, speed: 1.3, waypoints: [[14, 5.6], [34, 5.6]]}
  - {id: 32, class: pedestrian, speed: 1.1, waypoints: [[24, 6.8], [4, 6.8]]}
  - {id: 33, class: pedestrian, speed: 1.1, waypoints: [[18, 6.8], [-2, 6.8]]}
  - {id: 34, class: pedestrian, speed: 1.1, waypoints: [[12, 6.8], [-8, 6.8]]}
  - {id: 35, class: pedestrian, speed: 1.1, waypoints: [[6, 6.8], [-14, 6.8]]}
  - {id: 36, class: pedestrian, speed: 1.5, waypoints: [[0, 8.0], [20, 8.0]]}
  - {id: 37, class: pedestrian, speed: 1.5, waypoints: [[9, 8.0], [29, 8.0]]}
  - {id: 38, class: pedestrian, speed: 1.5, waypoints: [[18, 8.0], [38, 8.0]]}
  - {id: 39, class: pedestrian, speed: 1.2, waypoints: [[26, -5.6], [6, -5.6]]}
  - {id: 40, class: pedestrian, speed: 1.2, waypoints: [[20, -5.6], [0, -5.6]]}
  - {id: 41, class: pedestrian, speed: 1.2, waypoints: [[14, -5.6], [-6, -5.6]]}
  - {id: 42, class: pedestrian, speed: 1.4, waypoints: [[1, -6.8], [21, -6.8]]}
  - {id: 43, class: pedestrian, speed: 1.4, waypoints: [[7, -6.8], [27, -6.8]]}
  - {id: 44, class: pedestrian, speed: 1.4, waypoints: [[13, -6.8], [33, -6.8]]}
  - {id: 45, class: pedestrian, speed: 1.4, waypoints: [[19, -6.8], [39, -6.8]]}
  - {id: 46, class: pedestrian, speed: 1.0, waypoints: [[22, -8.0], [2, -8.0]]}
  - {id: 47, class: cyclist, speed: 4.3, waypoints: [[-5, -4.0], [45, -4.0]]}
  - {id: 48, class: cyclist, speed: 4.3, waypoints: [[5, -4.0], [55, -4.0]]}
  - {id: 49, class: cyclist, speed: 4.3, waypoints: [[15, -4.0], [65, -4.0]]}
  - {id: 50, class: cyclist, speed: 4.3, waypoints: [[25, -4.0], [75, -4.0]]}
  - {id: 51, class: cyclist, speed: 4.6, waypoints: [[34, 4.0], [-16, 4.0]]}
  - {id: 52, class: cyclist, speed: 4.6, waypoints: [[24, 4.0], [-26, 4.0]]}
  - {id: 53, class: cyclist, speed: 4.6, waypoints: [[14, 4.0], [-36, 4.0]]}
  - {id: 54, class: cyclist, speed: 4.6, waypoints: [[4, 4.0], [-46, 4.0]]}
