# Operator script of tether_effect and tether_effect_free (hrov_operator/script.py documents the format).
name: tether_effect
steps:
  - {at: 1.0, do: note, text: "tether effect survey: lawnmower in AUV-T at 10 m, 0.3 m/s"}
  # LAWNMOWER n0 e0 heading_deg leg spacing legs LEFT|RIGHT (hrov_control mission format).
  - do: mission_text
    name: survey
    text: |
      SPEED 0.3
      DEPTH 10
      RADIUS 1
      LAWNMOWER 30 -15 0 30 10 4 RIGHT
  - {wait_for: {event: task_done, name: survey}, timeout_s: 800}
  - {after: 2.0, do: end}
