# Operator script of fault_link (hrov_operator/script.py documents the format). The mission
# goes over the acoustic link; the link alert arrives (after the link is back) as the acoustic
# link's emergency request and is answered continue; the script ends when the line is done.
name: fault_link
steps:
  - {at: 1.0, do: note, text: "acoustic link loss rate 1 from 30 s to 70 s"}
  - do: mission_text
    name: line
    text: |
      SPEED 0.4
      DEPTH 8
      RADIUS 1
      LINE 0 5 60 5
  - {wait_for: {event: alert, type: obstacle_emergency}, timeout_s: 150}
  - {wait_for: {event: task_done, name: line}, timeout_s: 150}
  - {after: 2.0, do: end}
answers:
  - {type: obstacle_emergency, option: continue, delay_s: 1.0}
