# wreck_site -- hrov_sim world (format: worlds/README.md). NED metres.
name: wreck_site
seabed: {depth_m: 30.0, reflectivity: 0.35, scatterer_density: 0.005, scatterer_reflectivity: 0.9}
support_ship: {north: 0, east: 0}
targets:
  - {name: wreck, north: 57.0, east: 45.2, depth: 27.0}   # 3 m off the starboard side, amidships
obstacles:
  - {name: wreck_hull, type: prism, points: [[50.67, 31.15], [66.91, 40.53], [70.83, 46.25], [63.91, 45.72], [47.67, 36.35]],
     top_depth: 25, bottom_depth: 30, reflectivity: 0.85, color: [0.45, 0.30, 0.20]}
  - {name: wreck_bridge, type: box, center: [58.7, 39.25, 23.5], size: [5, 4, 3], yaw_deg: 30, reflectivity: 0.8, color: [0.40, 0.32, 0.25]}
  - {name: wreck_mast, type: cylinder, center: [64.3, 42.5, 21.0], radius: 0.3, height: 8, reflectivity: 0.7, color: [0.35, 0.25, 0.2]}
  - {name: wreck_stern_debris, type: box, center: [48.0, 34.5, 29.2], size: [3, 2, 1.6], yaw_deg: 75, reflectivity: 0.7}
  - {name: boulder, type: mesh, file: meshes/rock.obj, position: [40, 25, 29.0], yaw_deg: 20, scale: 1.5, reflectivity: 0.6, color: [0.45, 0.43, 0.40]}
  - {name: buoy_anchor, type: sphere, center: [30, 60, 29.4], radius: 0.8, reflectivity: 0.9}
