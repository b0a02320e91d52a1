# ice_wall -- hrov_sim world (format: worlds/README.md). NED metres.
# Vertical avoidance (issue 21, scenario avoid_vertical_keel): a 300 m long, 10 m thick ice
# wall hangs from the surface to 18 m across the path, 60 m north of the start; free water
# under its keel down to the 80 m seabed. Going around is 150 m to either side.
name: ice_wall
seabed: {depth_m: 80.0, reflectivity: 0.3, scatterer_density: 0.005}
support_ship: {north: -20, east: 0}
targets:
  - {name: goal, north: 130, east: 0, depth: 6}
obstacles:
  - {name: ice_wall, type: prism, points: [[60, -150], [60, 150], [70, 150], [70, -150]],
     top_depth: 0, bottom_depth: 18, reflectivity: 0.7, color: [0.80, 0.88, 0.95]}
