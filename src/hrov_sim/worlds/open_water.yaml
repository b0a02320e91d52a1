# open_water -- hrov_sim world (format: worlds/README.md). NED metres.
# A flat, empty survey area in front of the support ship, for the tether cable scenarios
# (thesis section 7.3.3): nothing but the seabed, so only the cable acts on the vehicle.
name: open_water
seabed: {depth_m: 40.0, reflectivity: 0.3, scatterer_density: 0.005, scatterer_reflectivity: 0.9}
support_ship: {north: 0, east: 0}
targets:
  - {name: survey_start, north: 40.0, east: 0.0, depth: 10.0}   # ~40 m from the ship (section 7.1.5)
