# Answer to a ModeRequest (Table A.3 "mode transition confirmation").
Header header
uint32 request_id
bool accepted
uint8 mode                   # mode after the request
string reason                # why refused; empty when accepted
