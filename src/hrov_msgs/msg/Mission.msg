# A mission file (hrov_control format, see hrov_control/README.md) sent as text.
Header header
string name
string text
