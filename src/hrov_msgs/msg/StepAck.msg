# Lockstep: a participant (e.g. the scripted operator) has processed simulation time
# header.stamp; the simulator does not step past it before every participant acknowledged.
Header header
string participant
# Operator commands (issue 16, exact repetition): the scripted operator reports how many
# commands it has published on /topside/cmd/* so far (commands_sent), the wired link how many
# of them it has received (commands_received, acknowledged as soon as each arrives). The
# simulator does not step past a tick before the link has received every command the operator
# sent up to it, so a command reaches the vehicle at the same tick in every run.
uint32 commands_sent
uint32 commands_received
