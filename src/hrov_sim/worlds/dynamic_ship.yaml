# dynamic_ship -- hrov_sim world (format: worlds/README.md). NED metres.
name: dynamic_ship
seabed: {depth_m: 40.0, reflectivity: 0.35, scatterer_density: 0.005}
support_ship: {north: 0, east: 0}
targets:
  - {name: goal, north: 150, east: 0, depth: 20}
obstacles:
  - {name: marker_rock, type: sphere, center: [30, 15, 39], radius: 1.5, reflectivity: 0.7}
moving_obstacles:
  # Starts 120 m to port (out of the sonar's 60 m range), crosses ahead of the vehicle's
  # path to the goal and stops across it at t = 62 s.
  - name: crossing_ship
    shape: {type: prism, points: [[-12, -4], [6, -4], [12, 0], [6, 4], [-12, 4]],
            top_depth: -5, bottom_depth: 5, reflectivity: 0.9, color: [0.35, 0.35, 0.38]}
    waypoints: [[70, -120, 20], [70, 4, 20]]
    speed_m_s: 2.0
    start_time_s: 0
    at_end: stop
    yaw_mode: heading
