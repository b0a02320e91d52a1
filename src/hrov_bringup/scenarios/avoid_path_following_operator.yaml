# Operator script of avoid_path_following (format: hrov_operator/script.py).
name: avoid_path_following
answers:
  - {type: obstacle_emergency, option: continue, delay_s: 2.0}
  - {type: proximity, option: acknowledge, delay_s: 1.0}
steps:
  - {at: 5.0, do: note, text: "avoid_path_following: lawnmower among ships, avoidance on"}
  - do: mission_text
    name: survey
    text: |
      SPEED 0.5
      DEPTH 29
      LAWNMOWER 20 -40 0 150 30 3 RIGHT
  # Measured (seed 1): 2120-2305 s; the return leg north of ship_5 can take a long gradual loop.
  - {wait_for: {event: task_done, name: survey}, timeout_s: 3100}
  - {after: 2.0, do: end}
