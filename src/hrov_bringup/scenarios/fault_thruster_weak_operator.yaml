# Operator script of fault_thruster_weak (hrov_operator/script.py documents the format). The thruster
# alert is answered "continue": the survey goes on with the weakened thruster.
name: fault_thruster_weak
answers:
  - {type: other, option: continue, delay_s: 2}
steps:
  - {at: 1.0, do: note, text: "thruster fault: t3_rear_starboard weakened to 40 % at 45 s"}
  - do: mission_text
    name: survey
    text: |
      DEPTH 6
      RADIUS 1
      SPEED 0.30
      LINE 20.0 -5.0 28.0 -5.0
      SPEED 0.50
      ARC 28.0 -3.0 28.0 -1.0 CW
      SPEED 0.60
      LINE 28.0 -1.0 20.0 -1.0
      SPEED 0.50
      ARC 20.0 1.0 20.0 3.0 CCW
      SPEED 0.25
      LINE 20.0 3.0 28.0 3.0
      SPEED 0.50
      ARC 28.0 5.0 28.0 7.0 CW
      SPEED 0.55
      LINE 28.0 7.0 20.0 7.0
      SPEED 0.50
      ARC 20.0 9.0 20.0 11.0 CCW
      SPEED 0.35
      LINE 20.0 11.0 28.0 11.0
      SPEED 0.50
      ARC 28.0 13.0 28.0 15.0 CW
      SPEED 0.60
      LINE 28.0 15.0 20.0 15.0
      SPEED 0.50
      ARC 20.0 17.0 20.0 19.0 CCW
      SPEED 0.30
      LINE 20.0 19.0 28.0 19.0
      SPEED 0.50
      ARC 28.0 21.0 28.0 23.0 CW
      SPEED 0.50
      LINE 28.0 23.0 20.0 23.0
  - {wait_for: {event: task_done, name: survey}, timeout_s: 380}
  - {after: 2.0, do: end}
