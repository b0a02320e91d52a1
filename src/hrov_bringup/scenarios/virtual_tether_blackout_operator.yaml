# Operator of the blackout test (virtual_tether_blackout.yaml): joystick only, through the
# acoustic link; it keeps sending during the blackout (it does not know the modem is deaf).
name: virtual_tether_blackout
steps:
  - {at: 5.0, do: note, text: "blackout test: driving in ROV-UNT over the acoustic link"}
  - do: joystick
    rate_hz: 5
    profile:
      - {duration: 50, surge: 0.3}
      - {duration: 6}
  - {after: 2.0, do: end}
