<?xml version="1.0"?>
<!-- Obstacle avoidance (hrov_avoidance/AvoidanceNodelet). Included by hrov_bringup/sim.launch
     with avoidance:=true; lockstep participant "avoidance". -->
<launch>
  <arg name="manager_args" default="load"/>
  <arg name="manager" default="vehicle_manager"/>
  <arg name="nodelet_pre" default="" doc="hrov_common/OnSharedThread MANAGER: on the manager's shared callback thread (hrov_bringup/sim.launch, shared_thread)"/>
  <arg name="nodelet_post" default="$(arg manager)" doc="the manager, or empty when nodelet_pre names it"/>
  <arg name="enabled" default="true" doc="initial value of the operator's avoidance flag (/hrov/avoidance/enable)"/>
  <arg name="lockstep_participant" default="avoidance"/>
  <!-- HROV_AVOIDANCE_CONFIG=FILE swaps the method parameters (e.g. emergency_corridor: false) for an experiment. -->
  <arg name="config_env" default="$(optenv HROV_AVOIDANCE_CONFIG)"/>
  <arg name="vertical" default="false" doc="vertical avoidance (over / under / around): config/avoidance_vertical.yaml"/>
  <arg name="config" default="$(eval arg('config_env') or find('hrov_avoidance') + ('/config/avoidance_vertical.yaml' if arg('vertical') else '/config/avoidance.yaml'))"/>
  <!-- The node's ROS parameters; the environment variable lets an experiment swap them without
       a new sim.launch argument (e.g. use_occupancy_veto: false). -->
  <arg name="node_config" default="$(optenv HROV_AVOIDANCE_NODE_CONFIG)" doc="empty: config/avoidance_node.yaml"/>
  <node pkg="nodelet" type="nodelet" name="avoidance" args="$(arg manager_args) $(arg nodelet_pre) hrov_avoidance/AvoidanceNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam if="$(eval node_config == '')" command="load" file="$(find hrov_avoidance)/config/avoidance_node.yaml"/>
    <rosparam unless="$(eval node_config == '')" command="load" file="$(arg node_config)"/>
    <param name="config_file" value="$(arg config)"/>
    <param name="enabled" value="$(arg enabled)"/>
    <param name="lockstep_participant" value="$(arg lockstep_participant)"/>
  </node>
</launch>
