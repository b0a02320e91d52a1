# ship_field -- hrov_sim world (format: worlds/README.md). NED metres.
name: ship_field
seabed: {depth_m: 30.0, reflectivity: 0.35, scatterer_density: 0.005}
support_ship: {north: 0, east: 0}
targets:
  - {name: goal, north: 200, east: 0, depth: 25}
obstacles:
  - {name: ship_a, type: prism, points: [[49.71, -29.64], [47.88, -8.72], [43.78, -2.05], [40.9, -9.33], [42.73, -30.25]],
     top_depth: 21, bottom_depth: 30, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_b, type: prism, points: [[53.04, 16.65], [55.91, 32.9], [53.91, 38.83], [50, 33.94], [47.14, 17.69]],
     top_depth: 21, bottom_depth: 30, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_c, type: prism, points: [[95.96, -8.99], [107.21, 10.5], [107.5, 18.99], [100.29, 14.5], [89.04, -4.99]],
     top_depth: 21, bottom_depth: 30, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_d, type: prism, points: [[157.74, -39.02], [151.07, -20.69], [145.55, -15.78], [144.49, -23.09], [151.16, -41.41]],
     top_depth: 21, bottom_depth: 30, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_e, type: prism, points: [[143.71, 9.7], [149.87, 26.61], [149.1, 33.28], [144.23, 28.66], [138.08, 11.75]],
     top_depth: 21, bottom_depth: 30, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_f, type: prism, points: [[176.63, -8.24], [190.72, -3.11], [194.4, 1.42], [188.67, 2.53], [174.58, -2.6]],
     top_depth: 21, bottom_depth: 30, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
