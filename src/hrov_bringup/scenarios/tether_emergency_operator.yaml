# Operator script of tether_emergency (hrov_operator/script.py documents the format).
# After the disconnect the wired link stops relaying to /topside: nothing after that point waits
# for a topside event; the script ends on simulation time.
name: tether_emergency
answers:
  - {type: tether_force, option: disconnect, delay_s: 3}
steps:
  - {at: 1.0, do: note, text: "tether emergency: path beyond the cable's reach in AUV-T"}
  - do: mission_text
    name: survey
    text: |
      SPEED 0.5
      DEPTH 10
      RADIUS 1
      LINE 40 0 130 0
      LINE 130 0 130 20
      LINE 130 20 60 20
  - {wait_for: {event: alert, type: tether_force}, timeout_s: 600}
  - {wait_for: {event: time, value: 400}, timeout_s: 900}
  - {do: end}
