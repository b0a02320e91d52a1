# hrov_oculus/OculusNodelet parameters (loaded by launch/oculus.launch). Every key: meaning,
# unit, default; bounds are checked at start (the node stops with the field, value and bound).
# Connection
host: ""                     # sonar IPv4 address; "" = discover it from its UDP status broadcasts
data_port: 52100             # TCP port of fire requests and pings [1, 65535]
status_port: 52102           # UDP port of the status broadcasts (discovery) [1, 65535]
discovery_timeout_s: 5.0     # one discovery attempt (0, 60] [s]
connect_timeout_s: 2.0       # one TCP connection attempt (0, 60] [s]
data_timeout_s: 3.0          # no ping for this long = connection lost, reconnect (0, 60] [s]
fire_period_s: 1.0           # resend the fire request this often; 0 = only on connect [0, 60] [s]
backoff_initial_s: 0.5       # first retry delay after a failure [0.01, 60] [s]; doubles per failure
backoff_max_s: 8.0           # retry delay bound [backoff_initial_s, 300] [s]
stale_after_s: 2.0           # /diagnostics goes ERROR when no ping for this long (0, 60] [s]
# SimpleFire v2 request
model: M1200d                # M750d or M1200d: sets the range limits below
master_mode: 1               # 1 = low frequency (M750d 750 kHz / M1200d 1.2 MHz, 130 deg),
                             # 2 = high frequency (M750d 1.2 MHz 70 deg / M1200d 2.1 MHz 60 deg)
ping_rate: 0                 # 0 normal 10 Hz, 1 high 15 Hz, 2 highest 40 Hz, 3 low 5 Hz, 4 lowest 2 Hz, 5 standby
range_m: 40.0                # range demand [m]: M750d [0.1, 120] (mode 1) / [0.1, 40] (mode 2);
                             # M1200d [0.1, 40] (mode 1) / [0.1, 10] (mode 2)
gain_percent: 50.0           # receiver gain [0, 100] [%]
gamma: 127                   # gamma correction, device units [1, 255]: 255 = 1.0, 127 = 0.5
data_16bit: false            # 16-bit pixels (else 8-bit); /hrov/sonar/raw is mono8 either way (16-bit / 256)
send_gain: false             # ask for the per-row gains (published in OculusPing.row_gains)
gain_assist: true            # the device's gain assistance
beams_512: true              # 512 beams (else 256)
speed_of_sound_m_s: 0.0      # 0 = computed by the device from the salinity; else [1400, 1600] [m/s]
salinity_ppt: 35.0           # [0, 50] [ppt]; 0 = fresh water
# Output
sonar_frame: sonar_link      # frame of /hrov/sonar/raw and /hrov/sonar/oculus/ping (hrov::FrameIds)
# The /hrov/sonar/raw layout: max_range_m and fov come from the detector's config file
# (detector_config, set by the launch file), the size from here.
raw_width: 512               # columns (beams) of /hrov/sonar/raw [16, 4096]
raw_height: 512              # rows (range bins) of /hrov/sonar/raw [16, 8192]
