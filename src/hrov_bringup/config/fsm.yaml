# hrov_fsm/FsmNodelet — operational modes, alerts, logbook.
allow_reconnect: false      # a released cable cannot be reconnected underwater
# Lockstep (simulation only; hrov_bringup/launch/sim.launch sets both, the real vehicle neither):
#   lockstep_participant: name under which the mode machine acknowledges each tick on
#     /sim/step_ack (text; default "" = not a participant). sim.launch: "fsm".
#   lockstep_after: the lockstep participants whose acknowledgement of tick t (and the thruster
#     command of t) the mode machine waits for before acknowledging t itself, so that every
#     request of tick t is handled and its mode published before the simulator starts the next
#     tick (list of names; default []; no empty name, not its own name). sim.launch: every
#     other participant of hrov_sim's lockstep_participants.
