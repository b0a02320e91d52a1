# hrov_fsm/FsmNodelet — operational modes, alerts, logbook.
allow_reconnect: false      # a released cable cannot be reconnected underwater
