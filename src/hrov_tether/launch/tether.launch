<?xml version="1.0"?>
<!-- The ANCF tether cable coupled to the simulation (included by hrov_bringup/sim.launch when
     tether:=true). Loads hrov_tether/TetherNodelet into the vehicle manager; it is the lockstep
     participant "tether" (sim.launch lists it in lockstep_participants). -->
<launch>
  <arg name="manager_args" default="load" doc="load (into a manager) or standalone"/>
  <arg name="manager" default="vehicle_manager"/>
  <arg name="nodelet_pre" default="" doc="hrov_common/OnSharedThread MANAGER: on the manager's shared callback thread (hrov_bringup/sim.launch, shared_thread)"/>
  <arg name="nodelet_post" default="$(arg manager)" doc="the manager, or empty when nodelet_pre names it"/>
  <arg name="world" default="$(find hrov_sim)/worlds/wreck_site.yaml" doc="world file: support_ship = ship end of the cable"/>
  <arg name="config" default="$(find hrov_tether)/config/tether.yaml" doc="cable, emergency, start-up and node parameters"/>
  <arg name="lockstep_participant" default="tether" doc="lockstep participant name (sim.launch lists it); empty: no acknowledgement"/>
  <arg name="emergency_source" default="" doc="measured | estimated (needs force_observer.launch); empty: node.emergency_source of the config"/>
  <node pkg="nodelet" type="nodelet" name="tether" args="$(arg manager_args) $(arg nodelet_pre) hrov_tether/TetherNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <param name="config_file" value="$(arg config)"/>
    <param name="world_file" value="$(arg world)"/>
    <param name="sim_namespace" value="/sim"/>
    <param name="lockstep_participant" value="$(arg lockstep_participant)"/>
    <param name="emergency_source" value="$(arg emergency_source)"/>
  </node>
</launch>
