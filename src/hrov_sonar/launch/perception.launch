<?xml version="1.0"?>
<!-- Perception: sonar / camera simulation (hrov_sim/PerceptionNodelet) and sonar obstacle
     detection + OctoMap (hrov_sonar/DetectionNodelet). Included by hrov_bringup/sim.launch
     with perception:=true; both load into the vehicle manager. Lockstep participant
     "perception": the simulator nodelet acknowledges the ticks without a ping, the detector
     the ticks with one (after publishing its obstacles). -->
<launch>
  <arg name="manager_args" default="load"/>
  <arg name="manager" default="vehicle_manager"/>
  <arg name="nodelet_pre" default="" doc="hrov_common/OnSharedThread MANAGER: on the manager's shared callback thread (hrov_bringup/sim.launch, shared_thread)"/>
  <arg name="nodelet_post" default="$(arg manager)" doc="the manager, or empty when nodelet_pre names it"/>
  <arg name="world" default="$(find hrov_sim)/worlds/ship_field.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="ping_rate_hz" default="2.0" doc="sonar pings per second of simulation time (&lt;= 12.5 Hz)"/>
  <arg name="camera" default="$(optenv HROV_PERCEPTION_CAMERA false)" doc="render the bow camera (~0.3 s per 768 x 492 frame here)"/>
  <arg name="camera_rate_hz" default="1.0" doc="camera frames per second of simulation time"/>
  <arg name="camera_phase_s" default="0.0" doc="simulation time of the first camera frame"/>
  <arg name="camera_modes" default="[]" doc="render the camera only in these modes, e.g. [ROV-T, ROV-UNT]; [] = always"/>
  <arg name="camera_source" default="sim" doc="sim = render the camera (camera:=true); blueos = the real BlueROV2 camera (hrov_camera/camera_stream.launch) on /hrov/camera/image instead"/>
  <arg name="camera_port" default="5600" doc="with camera_source:=blueos: UDP port of the BlueOS video stream"/>
  <!-- camera_source must be sim or blueos (anything else stops the launch naming it) -->
  <arg name="camera_source_checked" value="$(eval camera_source if camera_source in ('sim', 'blueos') else {}['camera_source must be sim or blueos, got ' + camera_source])"/>
  <arg name="sim_config" default="$(find hrov_sonar)/config/perception_sim.yaml"/>
  <arg name="detection_config" default="$(find hrov_sonar)/config/sonar_detection_sim.yaml"/>

  <node pkg="nodelet" type="nodelet" name="perception_sim" args="$(arg manager_args) $(arg nodelet_pre) hrov_sim/PerceptionNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(arg sim_config)"/>
    <param name="world_file" value="$(arg world)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="sonar/ping_rate_hz" value="$(arg ping_rate_hz)"/>
    <param if="$(eval camera_source_checked == 'sim')" name="camera/enabled" value="$(arg camera)"/>
    <param unless="$(eval camera_source_checked == 'sim')" name="camera/enabled" value="false"/>
    <param name="camera/rate_hz" value="$(arg camera_rate_hz)"/>
    <param name="camera/phase_s" value="$(arg camera_phase_s)"/>
    <rosparam param="camera/modes" subst_value="true">$(arg camera_modes)</rosparam>
  </node>

  <include if="$(eval camera_source_checked == 'blueos')" file="$(find hrov_camera)/launch/camera_stream.launch">
    <arg name="port" value="$(arg camera_port)"/>
  </include>

  <node pkg="nodelet" type="nodelet" name="sonar_detection" args="$(arg manager_args) $(arg nodelet_pre) hrov_sonar/DetectionNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_sonar)/config/detection_node.yaml"/>
    <param name="config_file" value="$(arg detection_config)"/>
  </node>
</launch>
