<?xml version="1.0"?>
<!-- Topside (ship) side of the acoustic link on the ship's own ROS master (two-master
     deployment, thesis 7.2): hrov_comms/TopsideGatewayNodelet talking AT commands over TCP to
     its modem (a real S2C, or modem_emulator in simulation). The operator console's topics
     (/topside/cmd/*, /topside/*) are on this master.
       roslaunch hrov_comms topside_master.launch modem_port:=4001
     The key must exist on both ends (hrov_codec keygen): it is not created here. -->
<launch>
  <arg name="manager_args" default="standalone"/>
  <arg name="manager" default=""/>
  <arg name="modem_host" default="127.0.0.1"/>
  <arg name="modem_port" doc="TCP port of the topside modem (AT commands)"/>
  <arg name="post_position" default="true" doc="post the ship position to the emulator (false for a real modem)"/>
  <arg name="ship_topic" default="topside/ship/position" doc="geometry_msgs/PointStamped, local NED"/>
  <arg name="config" default="$(find hrov_comms)/config/acoustic.yaml" doc="gateway and modem parameters (path or config name)"/>
  <arg name="key_file" default="$(optenv HROV_LINK_KEY ~/.hrov/link.key)" doc="shared link key"/>
  <arg name="config_file" value="$(eval config if '/' in config else find('hrov_comms') + '/config/' + (config if config.endswith('.yaml') else config + '.yaml'))"/>
  <node pkg="nodelet" type="nodelet" name="topside_gateway" args="$(arg manager_args) hrov_comms/TopsideGatewayNodelet $(arg manager)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(find hrov_comms)/config/acoustic.yaml"/>
    <rosparam command="load" file="$(arg config_file)"/>
    <param name="create_key_if_missing" value="false"/>
    <param name="key_file" value="$(arg key_file)"/>
    <param name="modem_host" value="$(arg modem_host)"/>
    <param name="modem_port" type="int" value="$(arg modem_port)"/>
    <param name="post_position" value="$(arg post_position)"/>
    <param name="ship_topic" value="$(arg ship_topic)"/>
  </node>
</launch>
