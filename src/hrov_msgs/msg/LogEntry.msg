# One logbook line (sim time in the header).
Header header
uint8 MODE=1
uint8 ALARM=2
uint8 TASK=3
uint8 NOTE=4
uint8 OPERATOR=5
uint8 SYSTEM=6
uint8 category
string text
