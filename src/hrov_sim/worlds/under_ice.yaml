# under_ice -- hrov_sim world (format: worlds/README.md). NED metres.
name: under_ice
seabed: {depth_m: 80.0, reflectivity: 0.3, scatterer_density: 0.005}
# The support ship 60 m south of the origin: the 100 m cable reaches the inner face of the
# iceberg but not under it (under_ice scenario: the tension emergency fires on the way under).
support_ship: {north: -60, east: 0}
targets:
  - {name: berg_face, north: 45, east: 0, depth: 10}
obstacles:
  # Arc-shaped iceberg: a 10 m thick curved wall (radius 45..55 m about the start) hanging
  # from the surface down to 15 m.
  - {name: iceberg, type: prism, points: [[27.5, -47.63], [31.55, -45.05], [35.35, -42.13], [38.89, -38.89], [42.13, -35.35], [45.05, -31.55], [47.63, -27.5], [49.85, -23.24], [51.68, -18.81], [53.13, -14.24], [54.16, -9.55], [54.79, -4.79], [55, 0], [54.79, 4.79], [54.16, 9.55], [53.13, 14.24], [51.68, 18.81], [49.85, 23.24], [47.63, 27.5], [45.05, 31.55], [42.13, 35.35], [38.89, 38.89], [35.35, 42.13], [31.55, 45.05], [27.5, 47.63], [22.5, 38.97], [25.81, 36.86], [28.93, 34.47], [31.82, 31.82], [34.47, 28.93], [36.86, 25.81], [38.97, 22.5], [40.78, 19.02], [42.29, 15.39], [43.47, 11.65], [44.32, 7.81], [44.83, 3.92], [45, 0], [44.83, -3.92], [44.32, -7.81], [43.47, -11.65], [42.29, -15.39], [40.78, -19.02], [38.97, -22.5], [36.86, -25.81], [34.47, -28.93], [31.82, -31.82], [28.93, -34.47], [25.81, -36.86], [22.5, -38.97]],
     top_depth: 0, bottom_depth: 15, reflectivity: 0.7, color: [0.80, 0.88, 0.95]}
  - {name: ice_block_0, type: sphere, center: [21.1, 19.3, 2.3], radius: 4.6, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_1, type: box, center: [13.3, 35.5, 2.4], size: [6.2, 6.6, 4.8], yaw_deg: 120, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_2, type: box, center: [33.4, -9.5, 4.5], size: [3.5, 4, 9.1], yaw_deg: 104, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_3, type: sphere, center: [4.0, 33.3, 2.4], radius: 4.8, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_4, type: box, center: [0.8, 38.6, 5.3], size: [7.4, 4.2, 10.7], yaw_deg: 138, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_5, type: box, center: [33.8, 10.1, 2.7], size: [3.9, 6.9, 5.4], yaw_deg: 98, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_6, type: sphere, center: [4.9, -11.1, 1.1], radius: 2.2, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_7, type: box, center: [-9.8, 14.2, 4.8], size: [4.7, 4.2, 9.7], yaw_deg: 123, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_8, type: box, center: [24.8, -25.2, 2.9], size: [5.4, 3.7, 5.8], yaw_deg: 5, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_9, type: sphere, center: [37.5, -11.4, 1.7], radius: 3.5, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_10, type: box, center: [8.8, 27.3, 4.2], size: [5.3, 5.8, 8.4], yaw_deg: 50, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_11, type: box, center: [-4.0, -20.3, 3.8], size: [7.1, 4.8, 7.6], yaw_deg: 134, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_12, type: sphere, center: [19.5, 22.5, 1.8], radius: 3.5, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: ice_block_13, type: box, center: [15.6, -11.0, 4.5], size: [3.7, 4.1, 8.9], yaw_deg: 23, reflectivity: 0.6, color: [0.78, 0.86, 0.94]}
  - {name: growler, type: mesh, file: meshes/growler.stl, position: [25, -8, 4.0], yaw_deg: 40, scale: 3.0, reflectivity: 0.6, color: [0.8, 0.88, 0.95]}
