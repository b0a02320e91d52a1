<?xml version="1.0"?>
<!-- Vehicle side of the acoustic link on the vehicle's own ROS master (two-master deployment,
     thesis 7.2): hrov_comms/VehicleGatewayNodelet talking AT commands over TCP to its modem
     (a real S2C at modem_host:modem_port, or modem_emulator in simulation).
       roslaunch hrov_comms vehicle_master.launch modem_port:=4002                  (standalone)
       roslaunch hrov_comms vehicle_master.launch modem_port:=4002 emulator:=true topside_port:=4001
     In hrov_bringup/sim.launch use it in place of acoustic.launch with manager_args:=load
     manager:=vehicle_manager lockstep:=true (it then acknowledges the ticks as `acoustic`).
     The key must exist on both ends (hrov_codec keygen): it is not created here. -->
<launch>
  <arg name="manager_args" default="standalone"/>
  <arg name="manager" default=""/>
  <arg name="nodelet_pre" default="" doc="hrov_common/OnSharedThread MANAGER: on the manager's shared callback thread (hrov_bringup/sim.launch, shared_thread)"/>
  <arg name="nodelet_post" default="$(arg manager)" doc="the manager, or empty when nodelet_pre names it"/>
  <arg name="seed" default="1" doc="emulator seed (emulator:=true)"/>
  <arg name="modem_host" default="127.0.0.1"/>
  <arg name="modem_port" doc="TCP port of the vehicle modem (AT commands)"/>
  <arg name="lockstep" default="false" doc="step on sim/ground_truth and ack the simulator's ticks as lockstep participant acoustic"/>
  <arg name="post_position" default="true" doc="post the vehicle position to the emulator (false for a real modem)"/>
  <arg name="emulator" default="false" doc="also start modem_emulator (simulation)"/>
  <arg name="topside_port" default="0" doc="with emulator:=true: the topside end's port"/>
  <arg name="config" default="$(find hrov_comms)/config/acoustic.yaml" doc="gateway and modem parameters (path or config name)"/>
  <arg name="key_file" default="$(optenv HROV_LINK_KEY ~/.hrov/link.key)" doc="shared link key"/>
  <arg name="config_file" value="$(eval config if '/' in config else find('hrov_comms') + '/config/' + (config if config.endswith('.yaml') else config + '.yaml'))"/>
  <include if="$(arg emulator)" file="$(find hrov_comms)/launch/modem_emulator.launch">
    <arg name="topside_port" value="$(arg topside_port)"/>
    <arg name="vehicle_port" value="$(arg modem_port)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="config" value="$(arg config_file)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="vehicle_gateway" args="$(arg manager_args) $(arg nodelet_pre) hrov_comms/VehicleGatewayNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_comms)/config/acoustic.yaml"/>
    <rosparam command="load" file="$(arg config_file)"/>
    <param name="create_key_if_missing" value="false"/>
    <param name="key_file" value="$(arg key_file)"/>
    <param name="modem_host" value="$(arg modem_host)"/>
    <param name="modem_port" type="int" value="$(arg modem_port)"/>
    <param name="lockstep_participant" value="$(eval 'acoustic' if lockstep else '')"/>
    <param name="post_position" value="$(arg post_position)"/>
  </node>
</launch>
