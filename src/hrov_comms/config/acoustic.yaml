# hrov_comms/AcousticLinkNodelet -- the acoustic virtual tether in the simulation
# (thesis ch. 4, 7.3.2). Loaded by launch/acoustic.launch. Times in simulation seconds.
key_file: ~/.hrov/link.key        # shared key (hrov_codec keygen); the same file on both ends
create_key_if_missing: true       # simulation only: both ends run here, so a new key is harmless
schema_file: ""                   # "" = config/gateway_schema.yaml (Tables A.2/A.3 + extensions)
codebook_file: ""                 # "" = config/vq_codebook.bin
mac_bits: 32
at_server_port: -1                # >= 0: serve the topside modem over TCP (two ROS masters)
modem:                            # EvoLogics S2C R 18/34 pair (section 4.1)
  burst_bit_rate: 8000.0          # bit/s effective
  instant_bit_rate: 1000.0
  burst_overhead_s: 0.05
  instant_overhead_s: 0.05
  ack_s: 0.05
  sound_speed_m_s: 1500.0
  max_range_m: 3500.0
  max_burst_bytes: 1024
  max_instant_bytes: 64
  burst_retries: 2
  retry_backoff_s: 0.5
  packet_loss: 0.0                # per packet attempt
  bit_error_rate: 0.0
  blackouts_s: []                 # [[start, end], ...] fault injection: nothing arrives
vehicle:
  period_s: 3.0                   # a frame about every 3 s (section 7.3.2)
  phase_s: 0.0
  budget_bytes: 1800              # frame budget (the code default, see VehicleOptions); the image takes what is left
  joystick_rate_hz: 10.0          # re-publication of the last joystick references
  joystick_timeout_s: 5.0         # no references for this long: stop re-publishing (vehicle stops)
  link_silence_s: 15.0            # no operator frame (one every topside/period_s) for this long while
                                  # untethered: fault link_silent on /hrov/faults/detections, s
  instant_alerts: true            # a new stopping alert also goes as an instant message
  images: true
  obstacle_distance_topic: hrov/sonar/closest_distance  # closest obstacle (Table A.3 obstacle_distance), m
  obstacle_distance_type: std_msgs/Float64  # std_msgs/Float64 | std_msgs/Float32 | hrov_msgs/AvoidanceStatus
                                            # (closest_distance_m; e.g. /hrov/avoidance/status)
  image_request_topic: hrov/comms/image_request     # hrov_msgs/ImageRequest from the wired link (tethered)
  sonar_topic: hrov/sonar/display                   # sensor_msgs/Image 600x504 bgr8 (VQ coded)
  camera_topic: hrov/camera/image                   # sensor_msgs/Image 768x492 bgr8/mono8 (DEBT coded, gray)
  ratio_field_scale: 10.0         # debt_compression_ratio field (0..100) = ratio / scale: 1:10 .. 1:1000
topside:
  period_s: 3.0
  phase_s: 1.5                    # half a period after the vehicle: the half-duplex channel is free
  budget_bytes: 600
  mission_budget_bytes: 8000      # a frame with a mission file may be this large (fragmented)
  joystick_active_s: 1.0          # joystick references older than this are not sent
  publish_when_tethered: false    # tethered, the wired link publishes the /topside topics
  # Operator inputs: the console's topics (hrov_operator console_model.COMMANDS)
  #   /topside/cmd/image_request     hrov_msgs/ImageRequest (source SONAR/CAMERA, compression_ratio
  #                                  1:R, roi_enabled, x0 y0 x1 y1, roi_shift), carried in every frame
  #   /topside/cmd/avoidance_enable  std_msgs/Bool, carried in every frame once set
  #   /topside/cmd/{waypoint,mission,mode_request,alert_response,task_command,joystick}
  # Outputs: decoded images on the topics below, compressed on /topside/link/image (LinkImage).
  image: sonar                    # request before the first ImageRequest: none | sonar | camera
  compression_ratio: 500          # camera 1:R before the first ImageRequest
  ratio_field_scale: 10.0         # as vehicle/ratio_field_scale (both ends must agree)
  roi_shift: 4
  roi: []                         # [x0, y0, x1, y1] camera pixels, empty = no ROI
  sonar_image_topic: topside/sonar/image    # sensor_msgs/Image bgr8 600x504 (decoded VQ)
  camera_image_topic: topside/camera/image  # sensor_msgs/Image mono8 (decoded DEBT)
