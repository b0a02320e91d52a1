<?xml version="1.0"?>
<!-- Acoustic virtual tether (included by hrov_bringup/sim.launch with acoustic:=true):
     S2C modem emulator + vehicle and topside gateways in the vehicle manager.
     config: a YAML path, or the name of a file in hrov_comms/config (e.g. acoustic_blackout),
     so that a scenario can pick a variant with launch_args {acoustic_config: NAME}. It is
     loaded on top of config/acoustic.yaml, so a variant lists only what it changes. -->
<launch>
  <arg name="manager_args" default="load"/>
  <arg name="manager" default="vehicle_manager"/>
  <arg name="nodelet_pre" default="" doc="hrov_common/OnSharedThread MANAGER: on the manager's shared callback thread (hrov_bringup/sim.launch, shared_thread)"/>
  <arg name="nodelet_post" default="$(arg manager)" doc="the manager, or empty when nodelet_pre names it"/>
  <arg name="seed" default="1"/>
  <arg name="config" default="$(find hrov_comms)/config/acoustic.yaml" doc="gateway and modem parameters (path or config name)"/>
  <arg name="key_file" default="$(optenv HROV_LINK_KEY ~/.hrov/link.key)" doc="shared link key"/>
  <arg name="config_file" value="$(eval config if '/' in config else find('hrov_comms') + '/config/' + (config if config.endswith('.yaml') else config + '.yaml'))"/>
  <node pkg="nodelet" type="nodelet" name="acoustic_link" args="$(arg manager_args) $(arg nodelet_pre) hrov_comms/AcousticLinkNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_comms)/config/acoustic.yaml"/>
    <rosparam command="load" file="$(arg config_file)"/>
    <param name="modem/seed" value="$(arg seed)"/>
    <param name="key_file" value="$(arg key_file)"/>
  </node>
</launch>
