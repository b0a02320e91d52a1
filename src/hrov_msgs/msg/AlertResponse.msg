# The operator's answer to an alert.
Header header
uint32 alert_id
string option
