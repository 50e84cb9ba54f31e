# A dense scene: 54 actors at once -- a queue of cars in each lane, a busy
# crosswalk and sidewalks, cyclists -- to load the tracker and check culling.
name: dense_scene
seed: 707
duration_s: 10
sensor: {preset: e1r}
actors:
  - {id: 1, class: car, speed: 7, waypoints: [[-2.0, -1.75], [73.0, -1.75]]}
  - {id: 2, class: car, speed: 7, waypoints: [[-9.5, -1.75], [65.5, -1.75]]}
  - {id: 3, class: car, speed: 7, waypoints: [[-17.0, -1.75], [58.0, -1.75]]}
  - {id: 4, class: truck, speed: 7, waypoints: [[-24.5, -1.75], [50.5, -1.75]]}
  - {id: 5, class: car, speed: 7, waypoints: [[-32.0, -1.75], [43.0, -1.75]]}
  - {id: 6, class: car, speed: 7, waypoints: [[-39.5, -1.75], [35.5, -1.75]]}
  - {id: 7, class: car, speed: 7, waypoints: [[-47.0, -1.75], [28.0, -1.75]]}
  - {id: 8, class: car, speed: 7, waypoints: [[-54.5, -1.75], [20.5, -1.75]]}
  - {id: 9, class: car, speed: 6, waypoints: [[32.0, 1.75], [-43.0, 1.75]]}
  - {id: 10, class: car, speed: 6, waypoints: [[39.5, 1.75], [-35.5, 1.75]]}
  - {id: 11, class: car, speed: 6, waypoints: [[47.0, 1.75], [-28.0, 1.75]]}
  - {id: 12, class: car, speed: 6, waypoints: [[54.5, 1.75], [-20.5, 1.75]]}
  - {id: 13, class: car, speed: 6, waypoints: [[62.0, 1.75], [-13.0, 1.75]]}
  - {id: 14, class: truck, speed: 6, waypoints: [[69.5, 1.75], [-5.5, 1.75]]}
  - {id: 15, class: car, speed: 6, waypoints: [[77.0, 1.75], [2.0, 1.75]]}
  - {id: 16, class: car, speed: 6, waypoints: [[84.5, 1.75], [9.5, 1.75]]}
  - {id: 17, class: car, speed: 5, waypoints: [[16.75, -28.0], [16.75, 32.0]]}
  - {id: 18, class: motorcycle, speed: 5.5, waypoints: [[13.25, 28.0], [13.25, -32.0]]}
  - {id: 19, class: car, speed: 5, waypoints: [[16.75, -21.5], [16.75, 38.5]]}
  - {id: 20, class: car, speed: 5.5, waypoints: [[13.25, 21.5], [13.25, -38.5]]}
  - {id: 21, class: car, speed: 5, waypoints: [[16.75, -15.0], [16.75, 45.0]]}
  - {id: 22, class: car, speed: 5.5, waypoints: [[13.25, 15.0], [13.25, -45.0]]}
  - {id: 23, class: car, speed: 5, waypoints: [[16.75, -8.5], [16.75, 51.5]]}
  - {id: 24, class: motorcycle, speed: 5.5, waypoints: [[13.25, 8.5], [13.25, -51.5]]}
  - {id: 25, class: car, speed: 5, waypoints: [[16.75, -2.0], [16.75, 58.0]]}
  - {id: 26, class: car, speed: 5.5, waypoints: [[13.25, 2.0], [13.25, -58.0]]}
  - {id: 27, class: car, speed: 5, waypoints: [[16.75, 4.5], [16.75, 64.5]]}
  - {id: 28, class: car, speed: 5.5, waypoints: [[13.25, -4.5], [13.25, -64.5]]}
  - {id: 29, class: pedestrian, speed: 1.31, waypoints: [[16.9, -6.5], [36.9, -6.5]]}
  - {id: 30, class: pedestrian, speed: 1.07, waypoints: [[18.2, 7.3], [38.2, 7.3]]}
  - {id: 31, class: pedestrian, speed: 1.17, waypoints: [[3.9, 7.3], [-16.1, 7.3]]}
  - {id: 32, class: pedestrian, speed: 1.57, waypoints: [[5.2, 7.3], [25.2, 7.3]]}
  - {id: 33, class: pedestrian, speed: 1.27, waypoints: [[9.3, 7.3], [29.3, 7.3]]}
  - {id: 34, class: pedestrian, speed: 1.30, waypoints: [[11.5, 7.3], [31.5, 7.3]]}
  - {id: 35, class: pedestrian, speed: 1.05, waypoints: [[12.5, -6.5], [32.5, -6.5]]}
  - {id: 36, class: pedestrian, speed: 1.01, waypoints: [[22.4, 7.3], [2.4, 7.3]]}
  - {id: 37, class: pedestrian, speed: 1.00, waypoints: [[10.0, 6.5], [30.0, 6.5]]}
  - {id: 38, class: pedestrian, speed: 1.04, waypoints: [[13.7, 6.5], [33.7, 6.5]]}
  - {id: 39, class: pedestrian, speed: 1.55, waypoints: [[5.9, 6.5], [25.9, 6.5]]}
  - {id: 40, class: pedestrian, speed: 1.52, waypoints: [[15.3, -7.3], [-4.7, -7.3]]}
  - {id: 41, class: pedestrian, speed: 1.47, waypoints: [[13.1, 7.3], [-6.9, 7.3]]}
  - {id: 42, class: pedestrian, speed: 1.38, waypoints: [[4.0, -6.5], [24.0, -6.5]]}
  - {id: 43, class: pedestrian, start_s: 0.0, speed: 1.3, waypoints: [[9.7, -9], [9.7, 9]]}
  - {id: 44, class: pedestrian, start_s: 1.5, speed: 1.3, waypoints: [[9.3, 9], [9.3, -9]]}
  - {id: 45, class: pedestrian, start_s: 3.0, speed: 1.3, waypoints: [[9.2, 9], [9.2, -9]]}
  - {id: 46, class: pedestrian, start_s: 4.5, speed: 1.3, waypoints: [[8.7, -9], [8.7, 9]]}
  - {id: 47, class: cyclist, speed: 4.23, waypoints: [[-5.0, -4.0], [45.0, -4.0]]}
  - {id: 48, class: cyclist, speed: 4.64, waypoints: [[34.0, 4.0], [-16.0, 4.0]]}
  - {id: 49, class: cyclist, speed: 4.22, waypoints: [[7.0, -4.0], [57.0, -4.0]]}
  - {id: 50, class: cyclist, speed: 4.70, waypoints: [[22.0, 4.0], [-28.0, 4.0]]}
  - {id: 51, class: cyclist, speed: 4.49, waypoints: [[19.0, -4.0], [69.0, -4.0]]}
  - {id: 52, class: cyclist, speed: 3.90, waypoints: [[10.0, 4.0], [-40.0, 4.0]]}
  - {id: 53, class: cyclist, speed: 3.58, waypoints: [[31.0, -4.0], [81.0, -4.0]]}
  - {id: 54, class: cyclist, speed: 4.16, waypoints: [[-2.0, 4.0], [-52.0, 4.0]]}
