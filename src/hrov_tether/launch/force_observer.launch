<?xml version="1.0"?>
<!-- The sensorless tether-force estimate (issue 15), vehicle side: hrov_tether/ForceObserverNodelet
     into the vehicle manager. With lockstep_participant set it is a lockstep participant (sim.launch lists
     it) so that the estimate of tick t is published before tick t + 1 on every run. -->
<launch>
  <arg name="manager_args" default="load" doc="load (into a manager) or standalone"/>
  <arg name="manager" default="vehicle_manager"/>
  <arg name="nodelet_pre" default="" doc="hrov_common/OnSharedThread MANAGER: on the manager's shared callback thread (hrov_bringup/sim.launch, shared_thread)"/>
  <arg name="nodelet_post" default="$(arg manager)" doc="the manager, or empty when nodelet_pre names it"/>
  <arg name="config" default="$(find hrov_tether)/config/force_observer.yaml" doc="vehicle model and observer tuning"/>
  <arg name="lockstep_participant" default="force_observer" doc="lockstep participant name; empty: no acknowledgement (real vehicle)"/>
  <node pkg="nodelet" type="nodelet" name="force_observer" args="$(arg manager_args) $(arg nodelet_pre) hrov_tether/ForceObserverNodelet $(arg nodelet_post)" output="screen">
    <remap if="$(eval manager_args == 'load')" from="/use_sim_time" to="loader/use_sim_time"/>  <!-- the loader process on wall time: no /clock to it -->
    <rosparam command="load" file="$(arg config)"/>
    <param name="lockstep_participant" value="$(arg lockstep_participant)"/>
  </node>
</launch>
