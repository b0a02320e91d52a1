<?xml version="1.0"?>
<!-- The whole HROV simulation, headless by default:
     simulator + vehicle side (nav, control, references selection, mode machine) in one nodelet
     manager, the wired tether link, the topside (scripted operator) and, with gui:=true, RViz. -->
<launch>
  <arg name="world" default="$(find hrov_sim)/worlds/wreck_site.yaml" doc="world file (hrov_sim/worlds)"/>
  <arg name="seed" default="1" doc="seed of every random process"/>
  <arg name="rtf" default="1.0" doc="real-time factor; 0 = as fast as possible"/>
  <arg name="initial_north" default="0.0"/>
  <arg name="initial_east" default="0.0"/>
  <arg name="initial_depth" default="3.0"/>
  <arg name="initial_yaw_deg" default="0.0"/>
  <arg name="initial_mode" default="AUV-T" doc="AUV-UNT, ROV-UNT, AUV-T or ROV-T"/>
  <arg name="script" default="" doc="operator script (YAML); empty: no scripted operator"/>
  <arg name="result" default="" doc="where the scripted operator writes its result (JSON)"/>
  <arg name="logbook" default="" doc="logbook file written by the mode machine"/>
  <arg name="bag" default="" doc="record the run to this bag; empty: no recording"/>
  <arg name="tick_profile" default="" doc="absolute path: the simulator writes its lockstep profile (where each tick's wall time went) there as JSON at the end of the run; empty: the log only"/>
  <arg name="record_topics" default="/sim/ground_truth /hrov/nav/state /hrov/refs/mission /hrov/refs/selected /hrov/refs/joystick /hrov/thrusters/command /sim/thrusters/applied /hrov/control/wrench /hrov/control/task_status /hrov/control/path /hrov/mode /hrov/logbook /hrov/alerts /hrov/refs/status /sim/current /sim/ship /topside/scenario /sim/world_markers /hrov/tether/marker /hrov/sonar/detection_markers /hrov/sonar/octomap_markers /topside/link/stats /hrov/comms/link_stats /tf /tf_static /hrov/nav/odom /sim/odom /hrov/tether/tension /sim/faults /hrov/faults/detections" doc="recorded topics; /tf, /tf_static and the odometry make the bag replay into RViz (hrov.rviz) on its own; /hrov/tether/tension fills the console snapshots' tension row"/>
  <arg name="extra_record_topics" default="" doc="more topics to record (space separated)"/>
  <arg name="bag_compression" default="lz4" doc="bag chunk compression: none, lz4 or bz2 (rosbag)"/>
  <arg name="current_ned" default="[0.0, 0.0, 0.0]" doc="constant current, NED m/s"/>
  <arg name="current_sigma" default="0.0" doc="Gauss-Markov current std dev, m/s"/>
  <arg name="startup_settle_s" default="" doc="wall time after the start-up barrier for processes outside the manager to connect before t = 0, s [0, 60]; empty: config/sim.yaml's (1 s). run_scenario sets 0: its scripted operator holds t = 0 until it is connected"/>
  <arg name="use_ground_truth" default="false" doc="navigation = simulator truth (debugging)"/>
  <arg name="faults_file" default="" doc="inject the faults: list of this file (a scenario; hrov_sim/faults.h); /sim/faults/inject adds one at run time"/>
  <arg name="gui" default="false" doc="start RViz (needs a display)"/>
  <arg name="use_nodelets" default="true" doc="one nodelet manager (true) or one process per node"/>
  <arg name="shared_thread" default="true" doc="with use_nodelets: every nodelet of the vehicle manager (the lockstep chain) on one shared callback thread (hrov_common/OnSharedThread), so that a tick's messages between them need no thread hand-off; false: on the manager's worker pool (same run, slower)"/>
  <arg name="tether" default="false" doc="simulate the ANCF tether cable (hrov_tether/launch/tether.launch)"/>
  <arg name="force_observer" default="false" doc="sensorless tether-force estimate (hrov_tether/launch/force_observer.launch), lockstep participant"/>
  <arg name="tether_emergency_source" default="" doc="measured | estimated: input of the tether emergency; empty: hrov_tether/config/tether.yaml"/>
  <arg name="acoustic" default="false" doc="acoustic modem link / virtual tether (hrov_comms/launch/acoustic.launch)"/>
  <arg name="acoustic_link" default="single" doc="single: both gateways and the modem emulator here (hrov_comms/acoustic.launch); vehicle: the vehicle gateway only, over TCP to hrov_comms/modem_emulator (start hrov_comms/topside_master.launch on the ship's master)"/>
  <arg name="acoustic_vehicle_port" default="4002" doc="with acoustic_link:=vehicle: the emulator's vehicle-end AT port"/>
  <arg name="acoustic_topside_port" default="4001" doc="with acoustic_link:=vehicle: the emulator's topside-end AT port"/>
  <arg name="acoustic_config" default="$(find hrov_comms)/config/acoustic.yaml" doc="modem emulator and gateway parameters"/>
  <arg name="perception" default="false" doc="sonar/camera simulation and obstacle detection (hrov_sonar/launch/perception.launch)"/>
  <arg name="camera" default="$(optenv HROV_PERCEPTION_CAMERA false)" doc="with perception: render the bow camera (hrov_sonar/launch/perception.launch)"/>
  <arg name="camera_rate_hz" default="1.0" doc="camera frames per second of simulation time"/>
  <arg name="camera_phase_s" default="0.0" doc="simulation time of the first camera frame"/>
  <arg name="camera_modes" default="[]" doc="render the camera only in these modes, e.g. [ROV-T, ROV-UNT]; [] = always"/>
  <arg name="camera_source" default="sim" doc="with perception: sim = the simulated camera (camera:=true), blueos = the real BlueROV2 camera stream (hrov_camera, H.264 RTP on UDP camera_port)"/>
  <arg name="camera_port" default="5600" doc="with camera_source:=blueos: UDP port of the BlueOS video stream"/>
  <arg name="avoidance" default="false" doc="obstacle avoidance (hrov_avoidance/launch/avoidance.launch)"/>
  <arg name="avoidance_vertical" default="false" doc="with avoidance: vertical avoidance too, over / under / around (hrov_avoidance/config/avoidance_vertical.yaml)"/>

  <param name="/use_sim_time" value="true"/>

  <!-- the lockstep participants on /sim/step_ack other than the mode machine (which waits for them) -->
  <arg name="lockstep_others" value="$(eval str([n for n, on in (('scripted_operator', script != ''), ('tether', tether), ('force_observer', force_observer), ('acoustic', acoustic), ('perception', perception), ('avoidance', avoidance)) if on]))"/>

  <group if="$(arg use_nodelets)">
    <node pkg="nodelet" type="nodelet" name="vehicle_manager" args="manager" output="screen">
      <param name="num_worker_threads" value="4"/>
    </node>
  </group>
  <arg name="manager_args" value="load" if="$(arg use_nodelets)"/>
  <arg name="manager_args" value="standalone" unless="$(arg use_nodelets)"/>
  <arg name="manager" value="vehicle_manager" if="$(arg use_nodelets)"/>
  <arg name="manager" value="" unless="$(arg use_nodelets)"/>
  <!-- a nodelet on the shared callback thread: `load hrov_common/OnSharedThread MANAGER TYPE` -->
  <arg name="on_shared" value="$(eval use_nodelets and shared_thread)"/>
  <arg name="nodelet_pre" value="hrov_common/OnSharedThread $(arg manager)" if="$(arg on_shared)"/>
  <arg name="nodelet_pre" value="" unless="$(arg on_shared)"/>
  <arg name="nodelet_post" value="" if="$(arg on_shared)"/>
  <arg name="nodelet_post" value="$(arg manager)" unless="$(arg on_shared)"/>

  <node pkg="nodelet" type="nodelet" name="sim" args="$(arg manager_args) $(arg nodelet_pre) hrov_sim/SimNodelet $(arg nodelet_post)" output="screen" required="true">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_bringup)/config/sim.yaml"/>
    <param name="world_file" value="$(arg world)"/>
    <param name="faults_file" value="$(arg faults_file)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="tick_profile_path" value="$(arg tick_profile)"/>
    <param if="$(eval startup_settle_s != '')" name="startup_settle_s" value="$(arg startup_settle_s)"/>
    <param name="rtf" value="$(arg rtf)"/>
    <param name="initial/north_m" value="$(arg initial_north)"/>
    <param name="initial/east_m" value="$(arg initial_east)"/>
    <param name="initial/depth_m" value="$(arg initial_depth)"/>
    <param name="initial/yaw_deg" value="$(arg initial_yaw_deg)"/>
    <rosparam param="current/mean_ned_m_s" subst_value="true">$(arg current_ned)</rosparam>
    <param name="current/gm_sigma_m_s" value="$(arg current_sigma)"/>
    <!-- Every process that must see each tick before the simulation goes on (hrov_msgs/StepAck
         on /sim/step_ack with its name): this is what makes a run repeat exactly. -->
    <!-- the scripted operator's commands reach the vehicle through the wired link: the simulator
         waits for it to have received each of them (hrov_msgs/StepAck, exact repetition) -->
    <param name="lockstep_command_relay" value="$(eval 'wired_link' if script != '' else '')"/>
    <!-- start-up barrier: every nodelet of the manager loaded before the first tick, so that none
         misses t = 0 (processes outside the manager, e.g. use_nodelets:=false: a 1 s settle) -->
    <param name="startup_manager" value="$(arg manager)"/>
    <rosparam param="startup_nodelets" subst_value="true">$(eval str(['nav', 'control', 'refsel', 'fsm', 'wired_link'] + (['uplink_bundle'] if script != '' else []) + (['recorder'] if bag != '' else []) + (['tether'] if tether else []) + (['force_observer'] if force_observer else []) + (['acoustic_link'] if acoustic and acoustic_link == 'single' else []) + (['vehicle_gateway'] if acoustic and acoustic_link == 'vehicle' else []) + (['perception_sim', 'sonar_detection'] if perception else []) + (['avoidance'] if avoidance else [])))</rosparam>
    <!-- the mode machine is a participant too: it acknowledges a tick after all the others
         (hrov_fsm/FsmNodelet ~lockstep_after), so a mode it publishes for tick t is applied at
         t + one tick in every run -->
    <rosparam param="lockstep_participants" subst_value="true">$(eval str(['fsm'] + [n for n in arg('lockstep_others').strip('[]').replace("'", '').split(', ') if n]))</rosparam>
  </node>

  <node pkg="nodelet" type="nodelet" name="nav" args="$(arg manager_args) $(arg nodelet_pre) hrov_nav/NavNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_bringup)/config/nav.yaml"/>
    <param name="use_ground_truth" value="$(arg use_ground_truth)"/>
    <param name="initial/north_m" value="$(arg initial_north)"/>
    <param name="initial/east_m" value="$(arg initial_east)"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="control" args="$(arg manager_args) $(arg nodelet_pre) hrov_control/ControlNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_bringup)/config/control.yaml"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="refsel" args="$(arg manager_args) $(arg nodelet_pre) hrov_fsm/RefSelNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_bringup)/config/refsel.yaml"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="fsm" args="$(arg manager_args) $(arg nodelet_pre) hrov_fsm/FsmNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <param name="initial_mode" value="$(arg initial_mode)"/>
    <param name="logbook_path" value="$(arg logbook)"/>
    <rosparam command="load" file="$(find hrov_bringup)/config/fsm.yaml"/>
    <param name="lockstep_participant" value="fsm"/>
    <rosparam param="lockstep_after" subst_value="true">$(arg lockstep_others)</rosparam>
  </node>

  <node pkg="nodelet" type="nodelet" name="wired_link" args="$(arg manager_args) $(arg nodelet_pre) hrov_comms/WiredLinkNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_bringup)/config/wired_link.yaml"/>
    <param name="lockstep_participant" value="$(eval 'wired_link' if script != '' else '')"/>
    <!-- tick marks for the scripted operator's uplink bundles (below) -->
    <param if="$(eval script != '')" name="tick_topic" value="/sim/uplink_tick"/>
  </node>

  <!-- Optional capabilities, each owned by its package. They load into the same manager. -->
  <include if="$(arg tether)" file="$(find hrov_tether)/launch/tether.launch">
    <arg name="manager_args" value="$(arg manager_args)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="nodelet_pre" value="$(arg nodelet_pre)"/>
    <arg name="nodelet_post" value="$(arg nodelet_post)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="emergency_source" value="$(arg tether_emergency_source)"/>
  </include>
  <include if="$(arg force_observer)" file="$(find hrov_tether)/launch/force_observer.launch">
    <arg name="manager_args" value="$(arg manager_args)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="nodelet_pre" value="$(arg nodelet_pre)"/>
    <arg name="nodelet_post" value="$(arg nodelet_post)"/>
  </include>
  <include if="$(eval acoustic and acoustic_link == 'single')" file="$(find hrov_comms)/launch/acoustic.launch">
    <arg name="manager_args" value="$(arg manager_args)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="nodelet_pre" value="$(arg nodelet_pre)"/>
    <arg name="nodelet_post" value="$(arg nodelet_post)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="config" value="$(arg acoustic_config)"/>
  </include>
  <!-- Two masters (a real deployment): only the vehicle gateway runs here, over TCP to the
       modem emulator (AT commands); the topside runs hrov_comms/topside_master.launch on the
       ship's own master. The link then runs on wall time: use rtf:=1. -->
  <include if="$(eval acoustic and acoustic_link == 'vehicle')" file="$(find hrov_comms)/launch/vehicle_master.launch">
    <arg name="manager_args" value="$(arg manager_args)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="nodelet_pre" value="$(arg nodelet_pre)"/>
    <arg name="nodelet_post" value="$(arg nodelet_post)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="config" value="$(arg acoustic_config)"/>
    <arg name="lockstep" value="true"/>
    <arg name="emulator" value="true"/>
    <arg name="modem_port" value="$(arg acoustic_vehicle_port)"/>
    <arg name="topside_port" value="$(arg acoustic_topside_port)"/>
  </include>
  <include if="$(arg perception)" file="$(find hrov_sonar)/launch/perception.launch">
    <arg name="manager_args" value="$(arg manager_args)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="nodelet_pre" value="$(arg nodelet_pre)"/>
    <arg name="nodelet_post" value="$(arg nodelet_post)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="camera" value="$(arg camera)"/>
    <arg name="camera_rate_hz" value="$(arg camera_rate_hz)"/>
    <arg name="camera_phase_s" value="$(arg camera_phase_s)"/>
    <arg name="camera_modes" value="$(arg camera_modes)"/>
    <arg name="camera_source" value="$(arg camera_source)"/>
    <arg name="camera_port" value="$(arg camera_port)"/>
  </include>
  <include if="$(arg avoidance)" file="$(find hrov_avoidance)/launch/avoidance.launch">
    <arg name="manager_args" value="$(arg manager_args)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="nodelet_pre" value="$(arg nodelet_pre)"/>
    <arg name="nodelet_post" value="$(arg nodelet_post)"/>
    <arg name="vertical" value="$(arg avoidance_vertical)"/>
  </include>

  <group if="$(eval script != '')">
    <!-- the operator's /topside topics, in per-tick bundles: its decisions repeat exactly -->
    <node pkg="nodelet" type="nodelet" name="uplink_bundle" args="$(arg manager_args) $(arg nodelet_pre) hrov_bringup/UplinkBundleNodelet $(arg nodelet_post)" output="screen">
      <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
      <rosparam command="load" file="$(find hrov_bringup)/config/uplink_bundle.yaml"/>
    </node>
    <node pkg="hrov_operator" type="scripted_operator" name="scripted_operator" output="screen" required="true">
      <param name="script" value="$(arg script)"/>
      <param name="result" value="$(arg result)"/>
      <param name="lockstep" value="true"/>
      <param name="uplink_bundle" value="/uplink_bundle"/>
    </node>
  </group>

  <group if="$(eval bag != '')">
    <node pkg="nodelet" type="nodelet" name="recorder" args="$(arg manager_args) $(arg nodelet_pre) hrov_bringup/RecorderNodelet $(arg nodelet_post)" output="screen">
      <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
      <param name="bag" value="$(arg bag)"/>
      <param name="compression" value="$(arg bag_compression)"/>
      <rosparam param="topics" subst_value="true">$(eval str((record_topics + ' ' + extra_record_topics).split()))</rosparam>
    </node>
  </group>

  <group if="$(arg gui)">
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(find hrov_bringup)/rviz/hrov.rviz"/>
    <node pkg="hrov_operator" type="viz_relay" name="viz_relay"/>
  </group>
</launch>
