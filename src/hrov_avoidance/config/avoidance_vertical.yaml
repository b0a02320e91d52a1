# hrov_avoidance method parameters with the vertical avoidance on (over, under or around;
# vertical.h, README "Vertical avoidance"). Every other key keeps its default, the values of
# config/avoidance.yaml. Used by sim.launch avoidance_vertical:=true (the avoid_vertical_*
# scenarios, under_ice_vertical and the campaign's vertical family).
avoidance:
  vertical:
    enabled: true
