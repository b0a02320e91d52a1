# low_wreck -- hrov_sim world (format: worlds/README.md). NED metres.
# Vertical avoidance (issue 21, scenario avoid_vertical_over): an 80 m long wreck lies across
# the path on the 48 m seabed, 60 m north of the start, its deck at 36 m; free water above it.
name: low_wreck
seabed: {depth_m: 48.0, reflectivity: 0.3, scatterer_density: 0.005}
support_ship: {north: -20, east: 0}
targets:
  - {name: goal, north: 130, east: 0, depth: 40}
obstacles:
  - {name: wreck_hull, type: prism, points: [[60, -40], [57, -30], [57, 30], [60, 40], [69, 40], [72, 30], [72, -30], [69, -40]],
     top_depth: 36, bottom_depth: 48, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
