# RPM of the 8 thrusters of the BlueROV2 Heavy (order: see hrov_bringup/config/vehicle.yaml).
Header header
float64[] rpm
