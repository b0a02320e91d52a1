# What the references selection passes on (thesis Fig. 7.1).
Header header
uint8 source                 # References.SOURCE_*
string source_name
uint32 rejected              # references rejected so far (NaN/inf/out of range)
string last_rejection
