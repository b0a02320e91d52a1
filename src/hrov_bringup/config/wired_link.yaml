# hrov_comms wired_link — topics carried by the tether cable while it is connected.
downlink:   # operator -> vehicle: [from, to, message type]
  - [/topside/cmd/mode_request, /hrov/mode_request, hrov_msgs/ModeRequest]
  - [/topside/cmd/waypoint, /hrov/control/waypoint, hrov_msgs/Waypoint]
  - [/topside/cmd/mission, /hrov/control/mission, hrov_msgs/Mission]
  - [/topside/cmd/task_command, /hrov/control/task_command, std_msgs/String]
  - [/topside/cmd/joystick, /hrov/refs/joystick, hrov_msgs/References]
  - [/topside/cmd/alert_response, /hrov/alert_response, hrov_msgs/AlertResponse]
  - [/topside/cmd/note, /hrov/logbook_note, std_msgs/String]
  - [/topside/cmd/avoidance_enable, /hrov/avoidance/enable, std_msgs/Bool]
  - [/topside/cmd/image_request, /hrov/comms/image_request, hrov_msgs/ImageRequest]
uplink:     # vehicle -> operator
  - [/hrov/nav/state, /topside/nav/state, hrov_msgs/NavState]
  - [/hrov/mode, /topside/mode, hrov_msgs/OperationalMode]
  - [/hrov/mode_confirmation, /topside/mode_confirmation, hrov_msgs/ModeConfirmation]
  - [/hrov/alerts, /topside/alerts, hrov_msgs/Alert]
  - [/hrov/logbook, /topside/logbook, hrov_msgs/LogEntry]
  - [/hrov/control/task_status, /topside/task_status, hrov_msgs/TaskStatus]
  - [/hrov/control/errors, /topside/control/errors, std_msgs/String]
  - [/hrov/refs/status, /topside/refs/status, hrov_msgs/SelectionStatus]
  - [/hrov/control/path, /topside/control/path, nav_msgs/Path]
  - [/hrov/tether/tension, /topside/tether/tension, std_msgs/Float64]          # console "tension" row, N
  - [/hrov/sonar/closest_distance, /topside/obstacle_distance, std_msgs/Float64]  # console "obstacle" row, m (+inf: none)
  - [/hrov/vehicle/autopilot, /topside/vehicle/autopilot, hrov_msgs/AutopilotStatus]  # console "Autopilot" box (hrov_ardusub, real vehicle only)
  - [/hrov/avoidance/vertical, /topside/avoidance/vertical, std_msgs/String]  # console "Vertical avoidance" box (JSON, on each change; vertical avoidance on only)
latched: [/topside/mode, /topside/alerts, /topside/refs/status, /topside/mode_confirmation, /topside/control/path, /topside/avoidance/vertical]
# [destination topic, minimum period (sim time, s)]: a list, since a map key starting with '/'
# would be loaded by rosparam as a global parameter and the throttle not apply.
throttle_s:
  - [/topside/nav/state, 0.5]
  - [/topside/tether/tension, 0.5]
  - [/topside/obstacle_distance, 0.5]
