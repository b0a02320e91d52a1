# lawnmower_ships -- hrov_sim world (format: worlds/README.md). NED metres.
name: lawnmower_ships
# Survey area for a lawnmower pattern: north 20..180, east -60..60 (see README).
seabed: {depth_m: 35.0, reflectivity: 0.35, scatterer_density: 0.005}
support_ship: {north: 0, east: 0}
targets:
  - {name: area_sw, north: 20, east: -60, depth: 28}
  - {name: area_ne, north: 180, east: 60, depth: 28}
obstacles:
  - {name: ship_0, type: prism, points: [[105.54, 6.3], [88.36, 10.58], [81.85, 8.85], [86.79, 4.27], [103.96, -0.01]],
     top_depth: 27, bottom_depth: 35, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_1, type: prism, points: [[116.34, -44.16], [115.67, -24.97], [111.75, -18.71], [108.28, -25.23], [108.95, -44.42]],
     top_depth: 27, bottom_depth: 35, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_2, type: prism, points: [[30.87, -26.93], [50.84, -21.2], [56.51, -15.88], [48.88, -14.38], [28.91, -20.11]],
     top_depth: 27, bottom_depth: 35, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_3, type: prism, points: [[49.08, 50.23], [29.84, 52.26], [23.07, 49.55], [29.13, 45.49], [48.37, 43.47]],
     top_depth: 27, bottom_depth: 35, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_4, type: prism, points: [[159.99, 16.98], [172.29, 34.55], [174.1, 42.01], [167.71, 37.76], [155.4, 20.19]],
     top_depth: 27, bottom_depth: 35, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_5, type: prism, points: [[165.25, -14.4], [148.47, -1.29], [140.81, 0.44], [144.34, -6.57], [161.13, -19.68]],
     top_depth: 27, bottom_depth: 35, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: ship_6, type: prism, points: [[133.04, 47.17], [114.47, 54.67], [107.12, 54.3], [112.15, 48.93], [130.72, 41.42]],
     top_depth: 27, bottom_depth: 35, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
