# Operator request to change the operational mode (or connect/disconnect the cable).
Header header
uint32 request_id
uint8 mode                   # target mode, OperationalMode constants
