# hrov_bringup/UplinkBundleNodelet (lockstep runs with a scripted operator): the /topside topics
# the scripted operator reads, carried to it in per-tick bundles so that its decisions repeat
# exactly (see the nodelet's header). A topic the operator reads that is not listed here is
# read directly, as before, and its timing is not exact (the operator warns at start-up).
topics:
  - /topside/nav/state
  - /topside/mode
  - /topside/mode_confirmation
  - /topside/alerts
  - /topside/task_status
  - /topside/control/errors
bundle_topic: sim/uplink_bundle   # relative: /sim/uplink_bundle in the root namespace
tick_topic: sim/uplink_tick
