# Lockstep: a participant (e.g. the scripted operator) has processed simulation time
# header.stamp; the simulator does not step past it before every participant acknowledged.
Header header
string participant
